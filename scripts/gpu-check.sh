#!/usr/bin/env bash
# GPU check for a machine with an NVIDIA GPU and no network: builds in
# release, runs the GPU tests (which must find the adapter), the standard
# pass on both backends for 1 000, 10 000 and 50 000 passes (or the sizes
# in $PASSES), the FASTSIM kernel's CPU-vs-GPU benchmark on 1 000 to
# 1 000 000 patches, and one wear run on each backend; writes everything
# to the directory given as the first argument, each file as it finishes.
#
# Without a Vulkan loader on the machine, bring Debian's packages in `.gl/`
# (see the device README): they are unpacked here first. With cargo and the
# dependencies in ~/.cargo it builds offline; without cargo it runs the
# binaries already built elsewhere (`cargo build --release && cargo test
# --release --test gpu --no-run`, then bring `target/release/railwear` and
# `target/release/deps/gpu-*`).
set -euo pipefail
out="${1:?usage: scripts/gpu-check.sh OUTPUT_DIR}"
mkdir -p "$out"
cd "$(dirname "$0")/.."
export PATH="$PATH:/sbin:/usr/sbin"

if ! ldconfig -p | grep -q libvulkan.so.1 && ls .gl/*.deb >/dev/null 2>&1; then
    for f in .gl/*.deb; do dpkg -x "$f" /; done
    ldconfig
fi
nvidia_icd=/usr/local/nvidia/share/vulkan/icd.d/nvidia_icd.json
if [ -z "${VK_DRIVER_FILES:-}" ] && [ -f "$nvidia_icd" ]; then
    export VK_DRIVER_FILES="$nvidia_icd"
fi
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-/tmp/railwear-xdg}"
mkdir -p "$XDG_RUNTIME_DIR" && chmod 700 "$XDG_RUNTIME_DIR"
export RAILWEAR_REQUIRE_GPU=1

{ nvidia-smi -L || true; } > "$out/machine.txt" 2>&1
nproc >> "$out/machine.txt"
if command -v cargo >/dev/null; then
    cargo build --release --offline 2>&1 | tail -3 > "$out/build.txt"
    cargo test --release --offline --test gpu -- --nocapture > "$out/gpu-tests.txt" 2>&1
else
    echo "no cargo: the binaries brought along" > "$out/build.txt"
    tests=$(ls -t target/release/deps/gpu-* | grep -v '\.d$' | head -1)
    "$tests" --nocapture > "$out/gpu-tests.txt" 2>&1
fi
bin=target/release/railwear
for n in ${PASSES:-1000 10000 50000}; do
    "$bin" bench --workload standard-pass --backend both --passes "$n" > "$out/bench-standard-pass-$n.txt" 2>&1
done
for n in 1000 10000 50000 1000000; do
    "$bin" bench --workload fastsim --backend both --patches "$n"
done > "$out/bench-fastsim.txt" 2>&1
for b in cpu gpu; do
    start=$(date +%s%N)
    "$bin" wear --route mountain --max-km 10000 --backend "$b" --verbose > "$out/wear-mountain-$b.txt" 2>&1
    echo "wall $(( ($(date +%s%N) - start) / 1000000 )) ms" >> "$out/wear-mountain-$b.txt"
done
echo "results in $out"
