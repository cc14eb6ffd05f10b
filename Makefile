# ADEA: the two commands a newcomer needs are `make run` and `make test`.
# Both install what is missing (scripts/install-deps.sh), configure and build into build/.
.PHONY: all deps build run figures test asan tsan fuzz bench format clean armel arm64 arm-test

all: build

deps:
	./scripts/install-deps.sh

build: deps
	cmake --preset default
	cmake --build --preset default

# The paper's experiment (experiments/paper.textproto) into out/paper, then its figures.
run: build
	./scripts/run-default.sh

# Every figure of the README's results, from experiments/ (paper, groups100, locality) into docs/
# (scripts/figures.sh; the experiments resume in out/, so a second call only redraws).
figures: build
	./scripts/figures.sh

test: build
	ctest --preset default

# ASan + UBSan build of all tests, in build-asan/. Thirteen tests are left out there (see the asan
# test preset): an actor's failure is rethrown on its fiber, and ASan cannot follow the stack
# switches of Debian's Boost.Context 1.74, which has no sanitizer annotations, so it aborts with a
# stack-buffer-overflow inside its own __asan_handle_no_return, or finds poison the unwinding left
# on the fiber's stack (stack-buffer-underflow in the next frames). Which of these tests trips over
# it depends on frame layout. They run in `make test`, and the seven runtime ones in `make tsan` too
# (the others: ResultsDbTest's recorders whose database write fails or whose resume computes another
# row or checks a batch against rows it lacks, the swarm resume that computes other rows, adea-robot
# failing on a full disk, in RobotProcesses, and the SPI driver failing on a Pi-puck's bad packets,
# in PipuckDriver).
asan: deps
	cmake --preset asan
	cmake --build --preset asan
	ctest --preset asan

# TSan build of the runtime tests (ctest label "runtime"), in build-tsan/.
tsan: deps
	cmake --preset tsan
	cmake --build --preset tsan --target test_runtime
	ctest --preset tsan

# The libFuzzer targets of fuzz/ (clang, ASan + UBSan, in build-fuzz/), each run FUZZ_SECONDS
# against its corpus fuzz/corpus/<target>/, two at a time; new coverage is merged into the corpus.
# Fails on any crash, leak, timeout or sanitizer report (fuzz/run.sh says how to reproduce it).
FUZZ_SECONDS ?= 30
fuzz: deps
	cmake --preset fuzz
	cmake --build --preset fuzz
	./fuzz/run.sh $(FUZZ_SECONDS)

# ARM cross builds for the robot (cmake/toolchain-<arch>.cmake): adea and adea-robot in
# build-armel/bin/ (32-bit, soft float: the e-puck's Linux board, any Raspberry Pi) and
# build-arm64/bin/ (a Pi Zero 2 or later on a 64-bit OS). The first run installs the cross
# compiler, qemu-user and the target's libraries (scripts/install-deps.sh --cross <arch>).
armel arm64:
	./scripts/install-deps.sh --cross $@
	cmake --preset $@
	cmake --build --preset $@

# The cross-built unit tests of sim/, hal/ and runtime/ under qemu-user, then the same bits:
# adea evaluate and adea evolve of each ARM build print what the host's build prints
# (scripts/arm-same-bits.sh), then two emulated adea-robot processes evolve on the host's adea
# world over TCP (scripts/arm-robot-world.sh). Not part of `make test`; CI (.ci/run) runs it. See the README (ARM).
ARM_ARCHES ?= armel arm64
arm-test: build
	for a in $(ARM_ARCHES); do \
	  ./scripts/install-deps.sh --cross $$a && cmake --preset $$a && \
	  cmake --build build-$$a -j2 --target adea adea-robot test_sim test_hal test_runtime && \
	  ctest --preset $$a && ./scripts/arm-same-bits.sh $$a && \
	  ./scripts/arm-robot-world.sh $$a || exit 1; \
	done

bench: build
	./build/bin/bench_sim
	./build/bin/bench_runtime

format:
	find apps bench fuzz hal results robot runtime sim tests view world -name '*.cpp' -o -name '*.hpp' | xargs clang-format -i

clean:
	rm -rf build build-asan build-tsan build-fuzz build-armel build-arm64
