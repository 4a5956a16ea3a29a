#!/usr/bin/env bash
# Every GPU figure of docs/howto/gpu.md in one run, for a machine with a CUDA GPU (GPU time is short:
# prepared here, run as one command). Installs the warp extra into the current environment (a CUDA build
# of torch must be there already), then prints, each under its own heading:
#   1. the card (nvidia-smi) and what `sim.backend=auto` picks;
#   2. the warp backend's tests (the parity tests run on Warp's CPU device and on CUDA where Warp sees it):
#      gear-ratio and model-law designs per world against C MuJoCo, the contact pool's overflow as an error
#      and one world's njmax overflow as its reset alone, the probe that sizes them, and a step without
#      CUDA graphs (the fallback for a driver older than 12.4) against the captured one; then whether this
#      machine's driver captures (the run prints it where it does not);
#   3. env_throughput at 4096 environments (raw MuJoCo Warp stepping, the env, env_vs_raw_ratio, memory);
#   4. training_throughput with the paper preset's network at 4096 environments (train_vs_env_ratio,
#      paper_study_hours);
#   5. a short paper-preset co-design on the GPU, end to end (2 generations).
# Usage: bash benchmarks/gpu_check.sh [OUT [STEP ...]]   (OUT: folder of the run, default gpu_check/;
# STEP: any of tests, env, train, codesign, default all; the card is printed each time). The steps' bounds
# add up to more than one device call may run (600 s), so a short device session runs them a call each:
#   bash benchmarks/gpu_check.sh gpu_check tests; ... env train; ... codesign
set -uo pipefail
cd "$(dirname "$0")/.."
out=${1:-gpu_check}
shift $(( $# > 0 ? 1 : 0 ))
steps=${*:-tests env train codesign}
for s in $steps; do
  case $s in tests|env|train|codesign) ;; *) echo "gpu_check: unknown step '$s' (tests, env, train, codesign)"; exit 2;; esac
done
mkdir -p "$out"
step() { echo; echo "=== $1 ==="; }
wanted() { [[ " $steps " == *" $1 "* ]]; }
status=0
run() { "$@" || { echo "FAILED ($?): $*"; status=1; }; }

pip install -q -e ".[gpu,dev]" || exit 1
step "card"
nvidia-smi --query-gpu=name,memory.total,driver_version --format=csv
python -c "import torch; print('torch', torch.__version__, 'cuda', torch.version.cuda, torch.cuda.get_device_name())"
if wanted tests; then
step "warp backend tests, CPU and CUDA"
run timeout 540 python -m pytest -q tests/envs/test_warp_*.py
python -c "import warp as wp; from eacorl.envs.warp_sim import capture_refusal as r; \
print('CUDA driver', wp.get_cuda_driver_version(), 'toolkit', wp.get_cuda_toolkit_version(), '->', \
r(wp.get_cuda_driver_version(), wp.get_cuda_toolkit_version(), wp.is_mempool_enabled('cuda')) or 'captured graphs')"
fi
if wanted env; then
step "env throughput, warp on cuda, 4096 environments"
run timeout 240 python benchmarks/env_throughput.py --backend warp --device cuda --num-envs 4096
fi
if wanted train; then
step "training throughput, paper network, warp on cuda, 4096 environments"
run timeout 300 python benchmarks/training_throughput.py --preset paper --backend warp --device cuda \
  --num-envs 4096 evolution.population_size=64
fi
if wanted codesign; then
step "a short co-design of the paper preset on the GPU"
rm -rf "$out/paper_gpu"
run timeout 540 eacorl codesign --preset paper --device cuda --out "$out/paper_gpu" evolution.generations=2 \
  codesign.base_iterations=50 codesign.adaptation_iterations=20
fi
exit $status
