# Two commands for a fresh Debian 12 machine: `make render` and `make test` (README.md).
BUILD ?= build
JOBS  ?= $(shell nproc)
DEBS  := cmake g++ make pkg-config libembree-dev libopenexr-dev libimath-dev \
         libopencolorio-dev libtinygltf-dev libtbb-dev libpng-dev libgtest-dev
SCENE ?= data/scenes/default.gltf
TERRELL := $(BUILD)/terrell

.PHONY: setup configure build render test clean

# Installs missing Debian packages when run as root; otherwise prints the exact line and stops.
setup:
	@missing=$$(for p in $(DEBS); do dpkg-query -W -f='$${Status}\n' $$p 2>/dev/null | grep -q 'install ok installed' || echo $$p; done); \
	if [ -n "$$missing" ]; then \
	  if [ "$$(id -u)" = 0 ]; then \
	    echo "Installing:" $$missing; \
	    apt-get update -q && DEBIAN_FRONTEND=noninteractive apt-get install -y -q $$missing; \
	  else \
	    echo "Missing Debian packages. Run as root:"; \
	    echo "  apt-get install -y $$missing"; exit 1; \
	  fi; \
	fi

configure: setup
	@[ -f $(BUILD)/CMakeCache.txt ] || cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release

build: configure
	cmake --build $(BUILD) -j $(JOBS)

render: build
	@mkdir -p out
	$(TERRELL) render $(SCENE) -o out/default.exr --preview out/default.png

test: build
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)

clean:
	rm -rf $(BUILD) out
