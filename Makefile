# swh: the README's commands. Every target installs what it needs (scripts/bootstrap), then
# configures once and builds with ccache into build/ (build-asan/ for the sanitizer run).
.PHONY: all bootstrap build test test-asan bench demo fuzz fuzz-campaign format format-check clean

JOBS ?= 2
CMAKE_FLAGS = -G Ninja -DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache
# ccache hits across checkouts in different folders (CI clones elsewhere).
export CCACHE_BASEDIR := $(CURDIR)
export CCACHE_NOHASHDIR := true

all: build

bootstrap:
	@scripts/bootstrap

build/build.ninja: | bootstrap
	cmake -S . -B build $(CMAKE_FLAGS) -DCMAKE_BUILD_TYPE=RelWithDebInfo

build-asan/build.ninja: | bootstrap
	cmake -S . -B build-asan $(CMAKE_FLAGS) -DCMAKE_BUILD_TYPE=Debug -DSWH_SANITIZE=ON -DSWH_BENCH=OFF

build-fuzz/build.ninja: | bootstrap
	cmake -S . -B build-fuzz $(CMAKE_FLAGS) -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DSWH_FUZZ=ON -DSWH_BENCH=OFF

build: bootstrap build/build.ninja
	cmake --build build -j $(JOBS)

test: build
	ctest --test-dir build -j $(JOBS) --output-on-failure

# Under the sanitizers a program runs 3 to 5 times slower. Left to the release build: the
# real-capture accuracy tests (label accuracy), the tests whose claim is real time (live cameras
# recorded at their rate by the daemons, the recorder itself being here in-process in
# Recorder.*; the operator's page within a second of an ingest, the studio being here in
# Studio.* and studio.review_page), and the kill -9 loop (the store code it runs is here in the
# store's own tests).
ASAN_EXCLUDE = ^(CaptureDay\.|StoreCli\.KillNineAnywhere|studio\.operator_page$$)
test-asan: bootstrap build-asan/build.ninja
	cmake --build build-asan -j $(JOBS)
	ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
	  LSAN_OPTIONS=suppressions=$(CURDIR)/tests/sanitizer/lsan.supp \
	  ctest --test-dir build-asan -j $(JOBS) --output-on-failure --label-exclude accuracy \
	  --exclude-regex '$(ASAN_EXCLUDE)'

bench: build
	build/bench/swh_bench
	build/bench/swh_capture_bench

demo: build
	scripts/demo build

# Builds the libFuzzer targets with clang; run one with e.g.
#   build-fuzz/tests/fuzz/c3d_fuzz -max_total_time=60 /tmp/c3d-corpus fixtures/fuzz/c3d_fuzz
FUZZ_TARGETS = $(patsubst tests/fuzz/%.cpp,%,$(filter-out tests/fuzz/replay_main.cpp,$(wildcard tests/fuzz/*.cpp)))
fuzz: bootstrap build-fuzz/build.ninja
	cmake --build build-fuzz -j $(JOBS) --target $(FUZZ_TARGETS)

# The mutation campaign for longer than CI's sample (tests/mutation/campaign.cpp): every input
# that fails is kept in fixtures/mutants, which CI replays.
HOURS ?= 1
fuzz-campaign: build
	build/tests/mutation/swh-mutation-campaign --work build/mutation-campaign --hours $(HOURS) \
	  --seed $$(date +%s) --jobs $(JOBS) --failures fixtures/mutants

SOURCE_DIRS = core author formats sqlite store unitdb motion ingest capture align prosody review studio nightly units \
  synth preview simulate apps tests bench examples include
SOURCES = $(shell find $(SOURCE_DIRS) -name '*.[ch]pp' 2>/dev/null)
format:
	clang-format -i $(SOURCES)

# CI: every source file as clang-format (.clang-format) writes it.
format-check: bootstrap
	@clang-format --dry-run --Werror $(SOURCES) && echo "format-check: $(words $(SOURCES)) files as clang-format writes them"

clean:
	rm -rf build build-asan build-fuzz out
