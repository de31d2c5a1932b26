#!/usr/bin/env bash
# Build the libFuzzer targets (preset `fuzz`, clang) and run each for SECONDS (default 20).
# Fails on the first crash, leak or sanitizer report. Working corpora go to build-fuzz/corpus/,
# crash reproducers to build-fuzz/artifacts/. Seeds: tests/fuzz/corpus/<target>/, the real NatNet
# packets ($FLOCK_TESTDATA_DIR or tests/data/natnet) and config/presets/*.conf.
set -euo pipefail

seconds="${1:-20}"
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${repo}/build-fuzz"
natnet_seeds="${FLOCK_TESTDATA_DIR:-${repo}/tests/data/natnet}"
jobs="${FUZZ_BUILD_JOBS:-2}"

cmake --preset fuzz -S "${repo}" >/dev/null
targets=(fuzz_natnet fuzz_tello_state fuzz_tello_link fuzz_id_parsers)
available="$(cmake --build "${build}" --target help 2>/dev/null || true)"
if grep -qw fuzz_config <<<"${available}"; then
  targets+=(fuzz_config fuzz_mode_machine)
else
  echo "run-fuzz: fuzz_config is not defined (flock_config missing); skipping it" >&2
fi
if grep -qw fuzz_cdr <<<"${available}"; then
  targets+=(fuzz_cdr)
else
  echo "run-fuzz: fuzz_cdr is not defined (fastddsgen, fastcdr or spdlog missing); skipping it" >&2
fi
cmake --build "${build}" -j"${jobs}" --target "${targets[@]}"

seed_dirs() {
  case "$1" in
    fuzz_natnet)
      if [[ -d "${natnet_seeds}" ]]; then
        local dir="${build}/seeds/natnet"
        mkdir -p "${dir}"
        cp "${natnet_seeds}"/*.bin "${dir}/"
        echo "${dir}"
      else
        echo "run-fuzz: no NatNet seeds at ${natnet_seeds}" >&2
      fi
      ;;
    fuzz_tello_state) echo "${repo}/tests/fuzz/corpus/tello_state" ;;
    fuzz_tello_link) echo "${repo}/tests/fuzz/corpus/tello_link" ;;
    fuzz_id_parsers) echo "${repo}/tests/fuzz/corpus/id_parsers" ;;
    fuzz_mode_machine) echo "${repo}/tests/fuzz/corpus/mode_machine" ;;
    fuzz_cdr) echo "${repo}/tests/fuzz/corpus/cdr" ;;
    fuzz_config)
      local dir="${build}/seeds/config"
      mkdir -p "${dir}"
      cp "${repo}"/tests/fuzz/corpus/config/* "${dir}/"
      cp "${repo}"/config/presets/*.conf "${dir}/" 2>/dev/null || true
      echo "${dir}"
      ;;
  esac
}

status=0
for target in "${targets[@]}"; do
  corpus="${build}/corpus/${target}"
  artifacts="${build}/artifacts/${target}/"
  mkdir -p "${corpus}" "${artifacts}"
  mapfile -t seeds < <(seed_dirs "${target}")
  echo "=== ${target}: ${seconds} s"
  if ! "${build}/fuzz/${target}" -max_total_time="${seconds}" -max_len=65536 -print_final_stats=1 \
      -artifact_prefix="${artifacts}" "${corpus}" "${seeds[@]}" 2>"${build}/${target}.log"; then
    echo "run-fuzz: ${target} FAILED; see ${build}/${target}.log and ${artifacts}" >&2
    tail -40 "${build}/${target}.log" >&2
    status=1
  fi
  grep -E '^stat::(number_of_executed_units|average_exec_per_sec|peak_rss_mb)' "${build}/${target}.log" || true
done
exit "${status}"
