# paraquad — the two commands a fresh Debian/Ubuntu machine needs: `make demo`, `make test`.
PRESET ?= release
BUILD  := build/$(PRESET)
JOBS   ?= $(shell nproc)
# Debian's python3 (where install-deps puts numpy, GDAL's bindings, meshio), not one that a
# virtualenv or pyenv puts first on PATH.
PYTHON ?= $(shell test -x /usr/bin/python3 && echo /usr/bin/python3 || echo python3)

.PHONY: all deps configure build test test-asan demo bench sweep fuzz docs clean format

all: build

deps:
	bash scripts/install-deps.sh

configure: deps
	cmake --preset $(PRESET) >/dev/null

build: configure
	cmake --build --preset $(PRESET) -j $(JOBS)

test: build
	ctest --preset $(PRESET) -j $(JOBS)

# The address + undefined-behaviour sanitizers over the test suite (gcc, the asan preset,
# its own build/asan, benchmarks off): every test but the heavy ones named in
# tests/asan_skip.txt (each over 15 s under the sanitizers on the 2-core development
# machine; the whole suite takes more than an hour there). Any report fails its test: ASan
# and LSan exit non-zero, UBSan aborts (-fno-sanitize-recover); Open MPI's own leaks are
# suppressed by tests/lsan.supp, each entry explained.
test-asan: deps
	cmake --preset asan -DPARAQUAD_BUILD_BENCH=OFF >/dev/null
	cmake --build --preset asan -j $(JOBS)
	ctest --preset asan -j $(JOBS) --timeout 900 -E "$$(grep -v '^#' tests/asan_skip.txt | sed -e 's/^/^/' -e 's/$$/$$/' | paste -sd'|')"

# The main job on the built-in key model: the region described and drawn, then meshed by
# the full pipeline (L_p-CVT, cvt-gp partition into 16 parts, parallel meshing, merge,
# relaxation), and the mesh checked against the region.
demo: build
	@mkdir -p out
	$(BUILD)/paraquad info builtin:key -o out/key.geojson --picture out/key-region.png
	$(BUILD)/paraquad mesh builtin:key -k 16 -o out/key.msh --picture out/key.png --report out/key.json
	$(BUILD)/paraquad quality out/key.msh --region builtin:key
	$(BUILD)/paraquad mesh builtin:key -k 16 --size-min 2 --size-max 20 -o out/key-graded.msh --picture out/key-graded.png --picture-size-field out/key-size-field.png --report out/key-graded.json
	$(BUILD)/paraquad info data/gulf_of_mexico.geojson.gz -o out/gulf-region.geojson
	$(PYTHON) scripts/synthetic_depth.py out/gulf-region.geojson out/gulf-depth.tif
	$(BUILD)/paraquad mesh data/gulf_of_mexico.poly.gz --size 5000 -k 16 --open-marker 2 --depth out/gulf-depth.tif -o out/gulf.gr3 --picture out/gulf.png --report out/gulf.json
	@echo "wrote out/key.geojson, out/key-region.png, out/key.msh, out/key.png, out/key.json, out/key-graded.msh (graded 2 to 20), out/key-graded.png, out/key-size-field.png, out/key-graded.json, out/gulf.gr3 (SCHISM grid of the Gulf of Mexico at 5 km: open boundary from the .poly's marker 2, depths from out/gulf-depth.tif, a synthetic raster), out/gulf.png (its boundary types coloured: open red, mainland black, islands brown), out/gulf.json"

bench: build
	bash bench/run.sh

# The random coast sweep (issue 21): SWEEP_COUNT regions from bench/coast_gen.py (fractal
# shorelines, fjords, pinches, tens to hundreds of islands, near-touching pairs; seeds from
# SWEEP_SEED0), each meshed with --method none, -k 16 and -k 64 and checked by
# tests/tools/check.py; every run valid or refused with exit 2, else non-zero
# (bench/sweep.sh; figures in bench/RESULTS.md § 10). SWEEP_KEEP=DIR keeps failing regions.
SWEEP_COUNT ?= 100
SWEEP_SEED0 ?= 1
sweep: build
	COUNT=$(SWEEP_COUNT) SEED0=$(SWEEP_SEED0) BIN=$(BUILD)/paraquad KEEP=$(SWEEP_KEEP) bash bench/sweep.sh

# libFuzzer harnesses (fuzz/): the `fuzz` preset (clang, address + undefined sanitizers,
# its own build/fuzz) builds only the harnesses, then every one runs FUZZ_SECONDS on a
# copy of its seed corpus (fuzz/run.sh; non-zero on a finding, saved under out/fuzz).
FUZZ_SECONDS ?= 60
FUZZ_RUN ?=  # the harnesses to run (poly msh geojson validate geometry); empty: all
FUZZ_TARGETS := fuzz_poly fuzz_msh fuzz_geojson fuzz_validate fuzz_geometry
fuzz: deps
	cmake --preset fuzz >/dev/null
	cmake --build --preset fuzz -j $(JOBS) --target $(FUZZ_TARGETS)
	bash fuzz/run.sh $(FUZZ_SECONDS) $(FUZZ_RUN)

# The library's API reference (Doxygen over include/paraquad and docs/API.md): HTML in
# build/docs/html; an undocumented public name or a doc error fails it.
docs: deps
	@rm -rf build/docs && mkdir -p build/docs
	PARAQUAD_DOCS_OUTPUT=build/docs doxygen docs/Doxyfile
	@echo "wrote build/docs/html/index.html"

format:
	clang-format -i $$(git ls-files '*.cpp' '*.hpp')

clean:
	rm -rf build out
