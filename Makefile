# hot: the two set-up commands of the README are `make run` and `make test`. Both install what is missing
# (Debian packages via apt-get), configure and build; they are idempotent.
BUILD ?= build
JOBS ?= 2
HOT := ./$(BUILD)/hot

.PHONY: deps configure build run test bench data clean

deps:
	@bash scripts/install-deps.sh

configure: deps
	@if [ ! -f $(BUILD)/build.ninja ]; then cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release; fi

build: configure
	cmake --build $(BUILD) -j $(JOBS)

# The main job, on an embedded default: a HOT mesh of the unit disk (500 vertices), with a picture and a report.
run: build
	@mkdir -p out
	$(HOT) optimize --domain disk --vertices 500 --seed 1 -o out/disk.mesh --svg out/disk.svg --report out/disk.json
	$(HOT) convert out/disk.mesh out/disk.vtu
	@echo "wrote out/disk.mesh (+ out/disk.sol weights), out/disk.vtu, out/disk.svg, out/disk.json"

test: build
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)

bench: build data
	./$(BUILD)/hot22_bench --points 1000000
	./$(BUILD)/optimize_bench --vertices 100000

# Real meshes that no one here wrote (CGAL's demo data), fetched from the Debian archive, not committed.
data:
	@bash scripts/fetch-test-data.sh

clean:
	rm -rf $(BUILD) out
