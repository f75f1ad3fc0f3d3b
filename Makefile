# Two commands for a fresh Debian 12 machine: `make render` and `make test` (README.md).
BUILD       ?= build
ASAN_BUILD  ?= build-asan
FUZZ_BUILD  ?= build-fuzz
FUZZ_SECONDS ?= 60
JOBS  ?= $(shell nproc)
DEBS  := cmake g++ make pkg-config libembree-dev libopenexr-dev libimath-dev \
         libopencolorio-dev libtinygltf-dev nlohmann-json3-dev libtbb-dev libpng-dev liblcms2-dev libgtest-dev \
         pybind11-dev python3-dev
# What the test suite needs beyond building: the study charts' matplotlib and the Python
# module's numpy and pytest (Debian's python3).
TEST_DEBS := python3-matplotlib python3-numpy python3-pytest
FUZZ_DEBS := clang libclang-rt-14-dev
# The programs the integration tests drive, without their recommends (a desktop's worth for
# Blender): Blender for the add-on (tests/blender/; numpy because Blender's glTF exporter imports
# it and Debian's blender does not depend on it), Slurm and munge for a one-node cluster
# (tests/slurm/).
INTEGRATION_DEBS := blender slurm-wlm munge
SCENE ?= data/scenes/terrell-cube.gltf
TERRELL := $(BUILD)/terrell

.PHONY: setup setup-test setup-fuzz configure build render check test test-sanitize fuzz bench bless studies clean

# Installs missing Debian packages when run as root; otherwise prints the exact line and stops.
# $(2): extra apt-get options.
define install_debs
	@missing=$$(for p in $(1); do dpkg-query -W -f='$${Status}\n' $$p 2>/dev/null | grep -q 'install ok installed' || echo $$p; done); \
	if [ -n "$$missing" ]; then \
	  if [ "$$(id -u)" = 0 ]; then \
	    echo "Installing:" $$missing; \
	    apt-get update -q && DEBIAN_FRONTEND=noninteractive apt-get install -y -q $(2) $$missing; \
	  else \
	    echo "Missing Debian packages. Run as root:"; \
	    echo "  apt-get install -y $(2) $$missing"; exit 1; \
	  fi; \
	fi
endef

setup:
	$(call install_debs,$(DEBS))

setup-test: setup
	$(call install_debs,$(TEST_DEBS))
	$(call install_debs,$(INTEGRATION_DEBS),--no-install-recommends)

# The fuzzer needs clang and its sanitizer/fuzzer runtimes; only `make test` and `make fuzz` do.
setup-fuzz: setup
	$(call install_debs,$(FUZZ_DEBS))

configure: setup
	@[ -f $(BUILD)/CMakeCache.txt ] || cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release

build: configure
	cmake --build $(BUILD) -j $(JOBS)

render: build
	@mkdir -p out
	$(TERRELL) render $(SCENE) -o out/default.exr --preview out/default.png

# The Release suite alone (a minute or two): what to run while developing.
check: setup-test build
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)

# Everything CI runs: the Release suite, the suite again under AddressSanitizer and
# UndefinedBehaviorSanitizer (without the tests labelled `integration`, which drive other
# programs — Blender, Slurm — and test no code of ours the unit tests miss), and the
# scene-loader fuzzer for FUZZ_SECONDS.
test: check test-sanitize fuzz

test-sanitize: setup-test
	@[ -f $(ASAN_BUILD)/CMakeCache.txt ] || cmake -S . -B $(ASAN_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTERRELL_SANITIZE=ON
	cmake --build $(ASAN_BUILD) -j $(JOBS)
	ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	  ctest --test-dir $(ASAN_BUILD) --output-on-failure -j $(JOBS) -LE integration

fuzz: setup-fuzz
	tests/fuzz/run.sh $(FUZZ_BUILD) $(FUZZ_SECONDS)

# Re-renders the spectral regression references (tests/regression/) on purpose.
bless: build
	cmake --build $(BUILD) --target bless

# The studies of the shipped scenes behind the charts in README.md (docs/studies/, minutes).
studies: setup-test build
	$(TERRELL) study speed-accuracy data/scenes/terrell-cube.gltf -o docs/studies/speed-accuracy
	$(TERRELL) study stability data/scenes/terrell-cube.gltf -o docs/studies/stability
	$(TERRELL) study sweep data/scenes/terrell-cube.gltf --node MovingCube --beta 0:0.9:10 -o docs/studies/sweep

# Everything BENCHMARKS.md reports, in one run (medians of 3, interleaved; a few minutes):
# SCENE's start-up, traversal, paths and snapshots, the swarm's k-sweep, and Embree's tutorial
# path tracer against its replica ("not installed" in out/bench.json without embree-tools).
BENCH_ARGS ?= --width 320 --height 180 --spp 4
bench: build
	@mkdir -p out
	$(TERRELL) bench $(SCENE) $(BENCH_ARGS) --json out/bench.json --embree-tutorial data/scenes/cornell-embree.gltf
	python3 data/scenes/make_scenes.py --bench-sphere out/bench-sphere.gltf
	$(TERRELL) bench out/bench-sphere.gltf --width 320 --height 320 --spp 32 --swarm-max 0 \
	  --json out/bench-sphere.json

clean:
	rm -rf $(BUILD) $(ASAN_BUILD) $(FUZZ_BUILD) out
