#!/usr/bin/env bash
# Whole-process speed of `cvarl identify` against the numpy reference
# (bench/sysid/numpy_cva.py, the same default method) on the 12 systems of one
# set of the benchmark class (docs/sysid.md, "Speed"):
#
#   bash bench/sysid/class_speed.sh [--set S]... [--repeat R] [--reference-blas]
#
# Writes each set's records with `cvarl bench systems` (default set 1;
# --set may be given more than once), then for each record runs
# `cvarl identify --data F --inputs u.. --outputs y..` R times (default 10:
# /usr/bin/time prints hundredths of a second) and the numpy reference once,
# each under /usr/bin/time -v, and prints a Markdown table of CPU seconds
# (user + sys, per run), peak RSS, the chosen (l, n) and whether both printed
# the same table, then the median ratio for N = 3000 and N = 20000.
#
# numpy runs single-threaded (OPENBLAS_NUM_THREADS=1) on OpenBLAS: the
# system's openblas-pthread if installed, else Debian's libopenblas0-pthread
# unpacked into the build folder (apt-get download, nothing installed), put
# first on LD_LIBRARY_PATH for numpy alone. --reference-blas keeps the
# system's default libblas.so.3 (Debian's reference BLAS when OpenBLAS is not
# installed). The build folder is $CVARL_BUILD or build/.
set -euo pipefail

root=$(cd "$(dirname "$0")/../.." && pwd)
build=${CVARL_BUILD:-$root/build}
cvarl=$build/bin/cvarl
sets=()
repeat=10
blas=openblas
while [ $# -gt 0 ]; do
  case $1 in
    --set) sets+=("$2"); shift 2 ;;
    --repeat) repeat=$2; shift 2 ;;
    --reference-blas) blas=reference; shift ;;
    *) echo "class_speed.sh: unknown argument '$1' (see the comment at the top)" >&2; exit 2 ;;
  esac
done
[ ${#sets[@]} -gt 0 ] || sets=(1)
case $repeat in ''|*[!0-9]*|0) echo "class_speed.sh: --repeat: a whole number >= 1" >&2; exit 2 ;; esac
[ -x "$cvarl" ] || { echo "class_speed.sh: $cvarl missing: cmake --build $build --target cvarl" >&2; exit 2; }

# The folder whose libblas.so.3 / liblapack.so.3 numpy loads.
blas_dir=""
if [ "$blas" = openblas ]; then
  system_dir=/usr/lib/x86_64-linux-gnu/openblas-pthread
  if [ -e "$system_dir/libblas.so.3" ]; then
    blas_dir=$system_dir
  else
    blas_dir=$build/openblas/root/usr/lib/x86_64-linux-gnu/openblas-pthread
    if [ ! -e "$blas_dir/libblas.so.3" ]; then
      mkdir -p "$build/openblas"
      (cd "$build/openblas" && apt-get download libopenblas0-pthread >/dev/null 2>&1 &&
        dpkg -x libopenblas0-pthread_*.deb root) ||
        { echo "class_speed.sh: cannot fetch libopenblas0-pthread (apt-get update?); or --reference-blas" >&2; exit 2; }
    fi
  fi
fi
numpy_so=$(/usr/bin/python3 -c 'import numpy.core._multiarray_umath as m; print(m.__file__)')
blas_used=$(LD_LIBRARY_PATH=$blas_dir ldd "$numpy_so" | awk '/libblas.so.3/ {print $3}')

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# CPU seconds (user + sys) and peak RSS (MB) from a /usr/bin/time -v report,
# the CPU divided by the number of runs it covers.
cpu_of() { awk -v runs="$2" '/User time/ {u = $NF} /System time/ {s = $NF} END {printf "%.3f", (u + s) / runs}' "$1"; }
rss_of() { awk '/Maximum resident/ {printf "%.1f", $NF / 1024}' "$1"; }
chosen_of() { sed -n 's/^chosen: l = \([0-9]*\)[^,]*, n = \([0-9]*\).*/\1, \2/p' "$1"; }

rows=$work/rows.tsv
: > "$rows"
for s in "${sets[@]}"; do
  "$cvarl" bench systems --set "$s" --out "$work/set-$s" > "$work/systems-$s.txt"
  while read -r stem n m q N seed; do
    f=$work/set-$s/$stem.csv
    header=$(head -1 "$f")
    inputs=$(tr ',' '\n' <<< "$header" | grep '^u' | paste -sd,)
    outputs=$(tr ',' '\n' <<< "$header" | grep '^y' | paste -sd,)
    args=(--data "$f" --inputs "$inputs" --outputs "$outputs")
    /usr/bin/time -v -o "$work/time.cvarl" bash -c \
      'for ((i = 0; i < $1; ++i)); do "$2" identify "${@:3}" > "$0" || exit 1; done' \
      "$work/cvarl.out" "$repeat" "$cvarl" "${args[@]}"
    OPENBLAS_NUM_THREADS=1 LD_LIBRARY_PATH=$blas_dir /usr/bin/time -v -o "$work/time.numpy" \
      /usr/bin/python3 "$root/bench/sysid/numpy_cva.py" "${args[@]}" > "$work/numpy.out"
    same=no
    cmp -s "$work/cvarl.out" "$work/numpy.out" && same=yes
    printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$s/${stem#system-}" "${n#n=} ${m#m=} ${q#q=}" "${N#N=}" \
      "$(cpu_of "$work/time.cvarl" "$repeat")" "$(cpu_of "$work/time.numpy" 1)" \
      "$(rss_of "$work/time.cvarl")" "$(rss_of "$work/time.numpy")" \
      "$(chosen_of "$work/cvarl.out")" "$(chosen_of "$work/numpy.out")" "$same" >> "$rows"
  done < "$work/systems-$s.txt"
done

echo "# sets ${sets[*]} of the benchmark class; cvarl $("$cvarl" --version | awk '{print $2}')" \
  "$(git -C "$root" rev-parse --short HEAD 2>/dev/null || true), $repeat runs each;" \
  "numpy $(/usr/bin/python3 -c 'import numpy; print(numpy.__version__)') on ${blas_used:-?}," \
  "OPENBLAS_NUM_THREADS=1; $(nproc) cores, $(uptime | sed 's/.*load average/load average/')"
echo
awk -F'\t' '
  BEGIN {
    print "| set/system | n m q | N | cvarl s | numpy s | ratio | cvarl MB | numpy MB | l, n (cvarl / numpy) | same table |"
    print "|---|---|---|---|---|---|---|---|---|---|"
  }
  {
    ratio = $4 > 0 ? $5 / $4 : 0
    printf "| %s | %s | %s | %.3f | %.2f | %.0fx | %.1f | %.1f | %s / %s | %s |\n", $1, $2, $3, $4, $5, ratio, $6, $7, $8, $9, $10
    r[$3] = r[$3] " " ratio
  }
  END {
    print ""
    for (N in r) {
      k = split(substr(r[N], 2), v, " ")
      for (i = 1; i <= k; ++i) for (j = i + 1; j <= k; ++j) if (v[j] < v[i]) { t = v[i]; v[i] = v[j]; v[j] = t }
      med = k % 2 ? v[(k + 1) / 2] : (v[k / 2] + v[k / 2 + 1]) / 2
      printf "median ratio, N = %s: %.1fx (%d systems)\n", N, med, k
    }
  }' "$rows"
