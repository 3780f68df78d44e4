# docs: the Doxygen documentation (API reference, tutorial, method pages, prism model) builds without a single
# warning, the bibliography is resolved, and every page the README links to is generated.
source "$(dirname "$0")/lib_e2e.sh"

OUT="$WORK/doc"
if bash "$ROOT/doc/build_docs.sh" "$OUT" >"$WORK/build_docs.log" 2>&1; then
  pass "doc/build_docs.sh: $(tail -1 "$WORK/build_docs.log")"
else
  fail "doc/build_docs.sh failed:"
  sed 's/^/    /' "$WORK/build_docs.log"
fi

HTML="$OUT/html"
for page in index tutorial_stereo_uncertainty_rig_accuracy stereo_uncertainty_methods \
            stereo_uncertainty_triangulation_costs stereo_uncertainty_linearization stereo_uncertainty_unscented \
            stereo_uncertainty_monte_carlo stereo_uncertainty_methods_point_sampling stereo_uncertainty_prism_model md_doc_conventions group__stereo__uncertainty; do
  [ -s "$HTML/$page.html" ] && pass "page $page" || fail "page $page.html was not generated"
done

# @cite resolved through bibtex: the bibliography lists the paper, and the pages link to it.
grep -q 'CITEREF_Gorevoy2018' "$HTML/citelist.html" 2>/dev/null && pass "bibliography has Gorevoy2018" \
  || fail "citelist.html lacks Gorevoy2018"
grep -q 'citelist.html#CITEREF_Gorevoy2018' "$HTML/group__stereo__uncertainty.html" 2>/dev/null \
  && pass "the module's group cites Gorevoy2018" || fail "the module's group page does not link the citation"
# The tutorial includes the C++ sample it walks through.
grep -q 'propagatePoint' "$HTML/tutorial_stereo_uncertainty_rig_accuracy.html" 2>/dev/null \
  && pass "the tutorial includes samples/stereo_calib_uncertainty.cpp" || fail "the tutorial lacks the sample's code"
# The formulas work offline: MathJax comes from Debian's libjs-mathjax, copied next to the pages, and no page
# loads anything from the network.
[ -s "$HTML/mathjax/MathJax.js" ] && [ -s "$HTML/mathjax/jax/output/HTML-CSS/jax.js" ] \
  && [ -s "$HTML/mathjax/jax/input/TeX/jax.js" ] && [ -s "$HTML/mathjax/extensions/tex2jax.js" ] \
  && ls "$HTML/mathjax/fonts/HTML-CSS/TeX/woff/MathJax_Main-Regular.woff" >/dev/null 2>&1 \
  && pass "MathJax is in html/mathjax ($(du -sh "$HTML/mathjax" | cut -f1))" || fail "html/mathjax is incomplete"
grep -q 'src="mathjax/MathJax.js"' "$HTML/stereo_uncertainty_linearization.html" 2>/dev/null \
  && pass "the pages load mathjax/MathJax.js" || fail "stereo_uncertainty_linearization.html does not load mathjax/MathJax.js"
remote=$(grep -l -E '<script[^>]+src="(https?:)?//' "$HTML"/*.html 2>/dev/null | head -3 || true)
[ -z "$remote" ] && pass "no page loads a script from the network" || fail "pages load remote scripts: $remote"
finish
