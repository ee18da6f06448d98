#!/bin/sh
# Redraw the figures docs/ shows from a cache that holds their runs, computing nothing
# (`mesoshock figures` only reads the cache): run from the repository root as
#
#   sh docs/figures/regenerate.sh CACHE
#
# after `mesoshock run experiments/paper-window.yaml --artifacts CACHE` (and the
# study below) have filled CACHE. MESOSHOCK names the binary (default: the release
# build). A run missing from CACHE is an error naming it.
set -eu
cache=${1:?usage: sh docs/figures/regenerate.sh CACHE}
bin=${MESOSHOCK:-target/release/mesoshock}
here=docs/figures
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# The paper's scene in its window at 5 per D: the paper's Figs. 2-4 at its times, the
# phase velocities at the last snapshot, the lengths against time.
"$bin" figures experiments/paper-window.yaml --artifacts "$cache" --out "$tmp/window" >/dev/null
run=$(ls -d "$tmp"/window/figures/*/)
for f in relaxation_lengths phase_velocities slices_0.8ns slices_11.1ns slices_19.3ns \
    profiles_19.3ns; do
    cp "$run/$f.png" "$here/paper-window-$f.png"
done

# Speed against accuracy: water onto gold, error against cost, one line per scheme (the
# lines whose runs CACHE holds; the study exits 1 naming the others, the chart is taken
# all the same).
"$bin" figures experiments/convergence.yaml --artifacts "$cache" --out "$tmp/conv" \
    >/dev/null || test -f "$tmp/conv/studies/convergence/convergence_water-gold.png"
cp "$tmp/conv/studies/convergence/convergence_water-gold.png" "$here/convergence_water-gold.png"

# The stability map of the leapfrog: outcome over v0 and CFL, one panel per metal.
"$bin" figures experiments/stability.yaml --artifacts "$cache" --out "$tmp/stab" >/dev/null
cp "$tmp/stab/studies/stability/stability_5.png" "$here/stability_5.png"

# The resolution study: the lengths over particles per D, one line per scheme and
# threshold. A study not yet through draws the runs that are (and exits 1 naming the
# others): the figure is taken all the same.
"$bin" figures experiments/window-resolution.yaml --artifacts "$cache" --out "$tmp/study" \
    >/dev/null || test -f "$tmp/study/studies/window-resolution/relaxation_length.png"
cp "$tmp/study/studies/window-resolution/relaxation_length.png" "$here/window-resolution.png"
