// Creep forces of a batch of Hertzian patches by a saturated creep law,
// one invocation per patch, by the laws of shared/creep_laws.wgsl. Its CPU
// twin is `kernels::creep_forces::cpu::creep_forces`.

@group(0) @binding(0) var<uniform> params: CreepParams;
@group(0) @binding(1) var<storage, read> patches: array<Patch>;
@group(0) @binding(2) var<storage, read_write> forces: array<CreepOutput>;

@compute @workgroup_size(WORKGROUP_SIZE)
fn creep_forces(@builtin(global_invocation_id) id: vec3<u32>) {
    let k = id.x;
    if k >= params.n_patches {
        return;
    }
    let p = patches[k];
    switch params.method {
        case CREEP_LINEAR: {
            let lin = linear_forces(p);
            forces[k] = CreepOutput(lin.x, lin.y, lin.z, 0.0);
        }
        case CREEP_SHEN_HEDRICK_ELKINS: {
            forces[k] = shen_hedrick_elkins(p);
        }
        case CREEP_POLACH: {
            forces[k] = polach(p, params.ka, params.ks);
        }
        default: {
            forces[k] = root_law(p);
        }
    }
}
