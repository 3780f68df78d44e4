#!/usr/bin/env bash
# Builds the HTML documentation (API reference of the module, tutorial, methods, prism model) with Doxygen.
#   doc/build_docs.sh [OUTPUT_DIR]      (default: build/doc; the pages are OUTPUT_DIR/html/index.html)
# Installs what is missing with apt-get (Debian 12: doxygen; bibtex, from texlive-binaries, for @cite; perl;
# libjs-mathjax), then fails with the warnings on stderr if Doxygen reports any warning. No LaTeX, no dot: a few
# seconds. The formulas are rendered by Debian's MathJax 2, copied into OUTPUT_DIR/html/mathjax (no CDN): the
# pages work offline and can be published as they are.
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
OUT="${1:-$ROOT/build/doc}"
mkdir -p "$OUT"
OUT="$(cd "$OUT" && pwd)"

# command -> Debian package that provides it
declare -A NEEDED=([doxygen]=doxygen [bibtex]=texlive-binaries [perl]=perl)
MATHJAX=/usr/share/javascript/mathjax  # Debian's libjs-mathjax
missing=()
for cmd in "${!NEEDED[@]}"; do
  command -v "$cmd" >/dev/null 2>&1 || missing+=("${NEEDED[$cmd]}")
done
[ -f "$MATHJAX/MathJax.js" ] || missing+=(libjs-mathjax)
if [ ${#missing[@]} -gt 0 ]; then
  echo "build_docs.sh: installing ${missing[*]}"
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  apt_install() { DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "$@" >/dev/null; }
  # A fresh machine may have no package lists yet: update only if the plain install fails.
  apt_install "${missing[@]}" || { $sudo apt-get update -qq && apt_install "${missing[@]}"; }
fi

# Doxygen runs bibtex in the output directory on a copy of the .bib and its own doxygen.bst. Without
# texlive-base, kpathsea's search paths do not include the current directory: give it explicitly.
export BSTINPUTS=".:${BSTINPUTS:-}"
export BIBINPUTS=".:${BIBINPUTS:-}"
export SU_DOC_OUTPUT="$OUT"

log="$OUT/doxygen_warnings.log"
rm -rf "$OUT/html" "$log"
start=$(date +%s%N)
rc=0
(cd "$ROOT" && doxygen doc/Doxyfile) >"$OUT/doxygen_stdout.log" 2>&1 || rc=$?
ms=$(( ($(date +%s%N) - start) / 1000000 ))
seconds=$(printf "%d.%02d" $((ms / 1000)) $(( (ms % 1000) / 10 )))

# Anything in the log is a warning (WARN_AS_ERROR = FAIL_ON_WARNINGS also makes doxygen exit non-zero);
# anything on doxygen's own output other than its progress lines is an error of an external step (bibtex).
if [ -s "$log" ] || [ "$rc" -ne 0 ] || [ -s "$OUT/doxygen_stdout.log" ]; then
  echo "build_docs.sh: doxygen failed (exit status $rc) with these warnings:" >&2
  cat "$log" "$OUT/doxygen_stdout.log" >&2 2>/dev/null || true
  exit 1
fi
if ! grep -q 'CITEREF_Gorevoy2018' "$OUT/html/citelist.html"; then
  echo "build_docs.sh: the bibliography (citelist.html) is empty: bibtex did not run" >&2
  exit 1
fi
# MathJax (Doxyfile: MATHJAX_RELPATH = mathjax): what the pages' configuration loads (tex2jax, TeX input,
# HTML-CSS output with the TeX web fonts, and the extensions they pull in), ~8 MB of the 54 MB package.
mkdir -p "$OUT/html/mathjax/jax/output" "$OUT/html/mathjax/fonts/HTML-CSS"
cp -RL "$MATHJAX/MathJax.js" "$MATHJAX/extensions" "$OUT/html/mathjax/"
cp -RL "$MATHJAX/jax/input" "$MATHJAX/jax/element" "$OUT/html/mathjax/jax/"
cp -RL "$MATHJAX/jax/output/HTML-CSS" "$OUT/html/mathjax/jax/output/"
cp -RL "$MATHJAX/fonts/HTML-CSS/TeX" "$OUT/html/mathjax/fonts/HTML-CSS/"
echo "build_docs.sh: $OUT/html/index.html (no warnings, ${seconds} s)"
