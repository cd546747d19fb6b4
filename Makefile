# paraquad — the two commands a fresh Debian/Ubuntu machine needs: `make demo`, `make test`.
PRESET ?= release
BUILD  := build/$(PRESET)
JOBS   ?= $(shell nproc)

.PHONY: all deps configure build test demo bench clean format

all: build

deps:
	bash scripts/install-deps.sh

configure: deps
	cmake --preset $(PRESET) >/dev/null

build: configure
	cmake --build --preset $(PRESET) -j $(JOBS)

test: build
	ctest --preset $(PRESET) -j $(JOBS)

# The main job on the built-in key model. Until the mesher lands (issue 3) this is
# `paraquad info` with a picture; the full pipeline replaces it (issue 6).
demo: build
	@mkdir -p out
	$(BUILD)/paraquad info builtin:key -o out/key.geojson --picture out/key.png
	$(BUILD)/paraquad info builtin:key --report out/key.json
	@echo "wrote out/key.geojson, out/key.png, out/key.json"

bench: build
	bash bench/run.sh

format:
	clang-format -i $$(git ls-files '*.cpp' '*.hpp')

clean:
	rm -rf build out
