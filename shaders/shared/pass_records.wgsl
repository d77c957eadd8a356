// Records of the pass-integration kernel (with shared/patch.wgsl), shared with the host
// (src/kernels/integrate_pass/records.rs mirrors each one field by field; tests/gpu.rs checks the layout).
// The fixed arrays bound a vehicle to 8 bodies, 8 connections and 4 wheelsets
// (a bogie vehicle: car body, two frames, four wheelsets).

// One body of the vehicle.
struct PassBody {
    mass: f32,         // [kg]
    yaw_inertia: f32,  // [kg m²]
    x: f32,            // centre ahead of the vehicle centre [m]
    guided: u32,       // 1: held on the track centre line
    wheelset: i32,     // its index among the wheelsets (leading first), −1 for a frame or body
    pad0: u32,
    pad1: u32,
    pad2: u32,
}

// A spring–damper stage between a parent and a child body.
struct PassConnection {
    parent: u32,
    child: u32,
    ky: f32,     // lateral stiffness [N/m]
    cy: f32,     // lateral damping [N s/m]
    k_yaw: f32,  // yaw stiffness [N m/rad]
    c_yaw: f32,  // yaw damping [N m s/rad]
    lateral_friction: f32,  // Coulomb limit of the lateral friction [N]
    yaw_friction: f32,      // Coulomb limit of the yaw friction torque [N m]
    semi_spacing: f32,      // the units' lateral half-distance [m]
    pad0: f32,
    pad1: f32,
    pad2: f32,
}

// One pass: the vehicle, where its track, alignment and contact table lie
// in their buffers, and the constants of its equations of motion.
struct PassJob {
    bodies: array<PassBody, 8>,
    connections: array<PassConnection, 8>,
    n_bodies: u32,
    n_connections: u32,
    n_wheelsets: u32,
    n_steps: u32,          // time steps of the pass
    segment_offset: u32,   // first of its track segments
    n_segments: u32,
    alignment_offset: u32, // first of its alignment samples
    n_alignment: u32,      // 0: no random alignment
    row_offset: u32,       // first patch row of its contact table (4 per table row)
    n_rows: u32,           // table rows
    wear_offset: u32,      // first of its wear records
    wear_capacity: u32,
    window_offset: u32,    // first of its Y/Q window samples (window_steps per wheel)
    window_steps: u32,     // steps in the 2 m sliding mean of Y/Q
    creep_method: u32,     // a CREEP_ code of the prelude
    friction_switch: u32,  // SWITCH_CONTACT_ANGLE, or SWITCH_WHEELSET_SHIFT (seed 001 eq. 11)
    joints: u32,           // 1: rail-joint dips
    joints_staggered: u32, // 1: right-rail joints half a rail behind the left's
    wear_wheelsets: u32,   // bit w set: wheelset w's wear samples are taken
    pad1: u32,
    speed: f32,            // [m/s]
    time_step: f32,        // [s]
    s0: f32,               // vehicle position at the start [m]
    wear_interval: f32,    // distance between wear samples [m]
    mu_tread: f32,         // tread friction [-]
    mu_flange: f32,        // flange friction [-]
    ka: f32,               // Polach's reduction factors [-]
    ks: f32,
    static_load: f32,      // static wheel load [N]
    sprung_share: f32,     // sprung mass per wheelset [kg]
    cg_height: f32,        // car body's centre of gravity above the rail [m]
    primary_kz: f32,       // primary vertical stiffness [N/m]
    nominal_radius: f32,   // wheelset spin V / r0 [m]
    shear_modulus: f32,    // [Pa]
    poisson: f32,          // [-]
    alignment_step: f32,   // spacing of the alignment samples [m]
    table_y0: f32,         // contact table's first shift [m]
    table_step: f32,       // [m]
    climb_left: f32,       // shift towards the left rail beyond which its flange has climbed [m]
    climb_right: f32,      // the same towards the right rail [m]
    nadal_limit: f32,      // [-]
    axle_load: f32,        // static axle load [N]
    initial_shift: f32,    // lateral shift of every free body at the start [m]
    settle_from: f32,      // vehicle position where the settling stretch starts [m]
    joint_spacing: f32,         // rail length [m]
    joint_vertical_depth: f32,  // [m]
    joint_vertical_length: f32, // [m]
    joint_lateral_depth: f32,   // [m]
    joint_lateral_length: f32,  // [m]
    wear_from: f32,        // a wheelset's own position from which its wear is sampled [m]
    wear_to: f32,          // ... and up to which (exclusive) [m]
    settle_split: f32,     // ... and where its second half starts [m]
}

// One section of the layout with its end values (track::Layout's segments).
struct TrackSegment {
    start: f32,           // [m]
    length: f32,          // [m]
    curvature0: f32,      // at the start [1/m]
    curvature1: f32,      // at the end [1/m]
    cant0: f32,           // cant angle at the start [rad]
    cant1: f32,           // at the end [rad]
    widening0: f32,       // gauge widening at the start [m]
    widening1: f32,       // at the end [m]
    top_of_rail_mu: f32,  // friction-modified rail tops [-]; negative: none
    gauge_face_mu: f32,   // lubricated gauge face [-]; negative: none
    pad0: f32,
    pad1: f32,
}

// One wheel's patch at one contact-table row, its Hertzian size at 1 N.
struct ContactPatchRow {
    present: u32,          // 0: no second patch in this row
    y_wheel: f32,          // point on the wheel profile [m]
    y_rail: f32,           // point on the rail profile [m]
    y_track: f32,          // lateral position in the track frame [m]
    contact_angle: f32,    // [rad]
    rolling_radius: f32,   // [m]
    gap: f32,              // vertical gap to the rail [m]
    a1: f32,               // semi-axis in the rolling direction at 1 N [m]
    b1: f32,               // lateral semi-axis at 1 N [m]
    approach1: f32,        // approach at 1 N [m]
    c11: f32,              // Kalker's coefficients [-]
    c22: f32,
    c23: f32,
    c33: f32,
    pad0: f32,
    pad1: f32,
}

// One wheel's running statistics (pass::results::WheelStats): each sum a
// vec2 of the total over past dispatches and the current dispatch's
// partial sum (zero between dispatches).
struct WheelProgress {
    distance: vec2<f32>,                // [m]
    q_sum: vec2<f32>,                   // ∫ Q ds [N m]
    y_sum: vec2<f32>,                   // ∫ Y ds, outwards positive [N m]
    yq_sum: vec2<f32>,                  // ∫ Y/Q ds [m]
    cksi_sum: vec2<f32>,                // ∫ |ξ| ds of the touching patch [m]
    ceta_sum: vec2<f32>,                // ∫ |η| ds [m]
    cphi_sum: vec2<f32>,                // ∫ |φ| ds [-]
    t_gamma_sum: vec2<f32>,             // ∫ Tγ ds [J]
    t_gamma_flange_sum: vec2<f32>,      // the flange patches' part [J]
    arc_distance: vec2<f32>,            // [m]
    arc_t_gamma_sum: vec2<f32>,         // [J]
    arc_t_gamma_no_spin_sum: vec2<f32>, // [J]
    flange_distance: vec2<f32>,         // [m]
    window_sum: vec2<f32>,              // Y/Q over the sliding window's steps [-]
    window_count: u32,                  // steps pushed into the window
    q_max: f32,                         // [N]
    q_min: f32,                         // [N]
    y_max: f32,                         // [N]
    yq_max: f32,                        // [-]
    yq_mean_max: f32,                   // largest 2 m sliding mean [-]
    normal_max: f32,                    // largest patch normal force [N]
    t_gamma_max: f32,                   // [N]
}

// One wheelset's extremes over the pass.
struct AxleTotals {
    sum_y_max: f32,     // largest |ΣY| [N]
    attack_max: f32,    // largest |ψ| [rad]
    lateral_max: f32,   // largest lateral displacement relative to the rails [m]
    settle_first_min: f32,  // its least over the first half of the settling stretch [m]
    settle_first_max: f32,  // ... and largest
    settle_second_min: f32, // the same over the second half [m]
    settle_second_max: f32,
    pad0: f32,
}

// A pass between dispatches and, after the last, its result: the RK4
// state, the statistics of every wheel (wheelset-major, left then right)
// and wheelset, and how far it got.
struct PassProgress {
    state: array<f32, 32>, // y, ψ of each body, then ẏ, ψ̇ [m, rad, m/s, rad/s]
    wheels: array<WheelProgress, 8>,
    axles: array<AxleTotals, 4>,
    step: u32,             // steps integrated
    samples: u32,          // wear samples taken
    evaluations: u32,      // patch evaluations in the dynamics
    wear_records: u32,     // wear records written
    derailment: u32,       // a DERAIL_ code of the prelude
    derail_wheelset: u32,
    derail_side: u32,      // 0 left, 1 right
    done: u32,             // 1: the pass has ended
    derail_s: f32,         // vehicle position [m]
    derail_value: f32,     // the criterion's value (load share, Y/Q mean, shift [m])
    derail_limit: f32,     // its limit (Nadal's, the climb shift [m])
    pad0: f32,
}

// One patch at one wear sample: its tangential problem for FASTSIM and
// where its wear goes (two places across a jump of the touching point).
struct WearRecord {
    problem: Patch,
    s: f32,                    // vehicle position [m]
    wheelset: u32,
    side: u32,                 // 0 left, 1 right
    patch_index: u32,          // 0 touching patch, 1 second patch
    y_wheel: f32,              // first place on the wheel [m]
    y_rail: f32,               // on the rail [m]
    contact_angle: f32,        // [rad]
    rolling_radius: f32,       // [m]
    weight: f32,               // its share of the patch [-]
    second_y_wheel: f32,       // second place (weight 1 − weight) [m]
    second_y_rail: f32,        // [m]
    second_contact_angle: f32, // [rad]
    second_rolling_radius: f32,// [m]
    approach: f32,             // elastic approach [m]
    t_gamma: f32,              // the dynamics' Tγ of the patch [N]
    pad0: f32,
}

// The dispatch: every pass advances by steps_per_dispatch steps.
struct PassBatchParams {
    n_passes: u32,
    steps_per_dispatch: u32,
    pad0: u32,
    pad1: u32,
}
