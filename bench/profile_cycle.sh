#!/usr/bin/env bash
# Instructions per control cycle of the Simbody engine, inclusive, stage by stage, counted by
# callgrind (exact and independent of the machine's load; docs/performance.md, "profile").
# Usage: bench/profile_cycle.sh [BIN_DIR [STEPS [MODEL...]]]
#   BIN_DIR: where haptictwin-profile-cycle is (default build/bin); STEPS: cycles counted
#   (default 2000, in runs of 1000 from the same start); MODELs: default all four built-in models, each free and with a stop held.
set -euo pipefail
bin=${1:-build/bin}
steps=${2:-2000}
shift $(($# < 2 ? $# : 2))
models=("$@")
[ ${#models[@]} -gt 0 ] || models=(panda ur16e scara excavator)
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

# label|a unique substring of the demangled function name (its inclusive cost; 0 if inlined away)
parts=(
  "cycle (adapter + step)|runCycles("
  "Engine::step|EngineBase::step("
  "StopStepper::step|StopStepper::step("
  "System::realize (all stages)|SimTK::System::realize("
  "  realize Position|MultibodySystemRep::realizePositionImpl("
  "  realize Velocity|MultibodySystemRep::realizeVelocityImpl("
  "  realize Dynamics|MultibodySystemRep::realizeDynamicsImpl("
  "    the twin's forces|TwinForceSubsystem::Rep::realizeSubsystemDynamicsImpl("
  "  realize Acceleration|MultibodySystemRep::realizeAccelerationImpl("
  "multiplyByMInv|SimbodyMatterSubsystem::multiplyByMInv("
)

printf '%-30s' "instructions per cycle"
for m in "${models[@]}"; do printf ' %16s %16s' "$m/free" "$m/limits"; done
printf '\n'
declare -A cost
for m in "${models[@]}"; do
  for sc in free limits; do
    f="$out/$m-$sc"
    valgrind --tool=callgrind --callgrind-out-file="$f.cg" --toggle-collect='*runCycles*' \
      "$bin/haptictwin-profile-cycle" "$m" "$sc" "$steps" >"$f.log" 2>&1 ||
      { cat "$f.log" >&2; exit 1; }
    callgrind_annotate --inclusive=yes --threshold=100 "$f.cg" >"$f.txt" 2>/dev/null
    for p in "${parts[@]}"; do
      pat=${p#*|}
      n=$( (grep -F "$pat" "$f.txt" || true) | head -1 | awk '{gsub(",", "", $1); print $1}')
      cost["$m/$sc/$pat"]=${n:-0}
    done
  done
done
for p in "${parts[@]}"; do
  label=${p%%|*}
  pat=${p#*|}
  printf '%-30s' "$label"
  for m in "${models[@]}"; do
    for sc in free limits; do
      printf ' %16s' "$(awk -v n="${cost[$m/$sc/$pat]}" -v s="$steps" 'BEGIN{printf "%.0f", n/s}')"
    done
  done
  printf '\n'
done
