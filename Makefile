# lrv - top-level build.  `make help` lists the targets; README.md explains them.
#
# One Makefile builds every configuration into its own folder under build/:
#   build/host     the native flight build (tests, programs)
#   build/asan     the same with AddressSanitizer + UndefinedBehaviorSanitizer
#   build/aarch64  cross build, tests run under qemu-aarch64
#   build/i686     cross build, tests run under qemu-i386
# A configuration is chosen with T=...; the cross and asan targets call this
# Makefile again with T set.

SHELL        := /bin/bash
.DEFAULT_GOAL := all
.DELETE_ON_ERROR:
.SECONDARY:

BUILD        ?= build
PREFIX       ?= /usr/local
T            ?= host
OUT          := $(BUILD)/$(T)
BIN          := $(BUILD)/bin
FUZZ_SECONDS ?= 60

ifeq ($(T),aarch64)
  CROSS  := aarch64-linux-gnu-
  RUNNER := qemu-aarch64
else ifeq ($(T),i686)
  CROSS  := i686-linux-gnu-
  RUNNER := qemu-i386
  # SSE2 arithmetic instead of x87 excess precision: float and double results
  # are then the IEEE ones, bit-identical to x86-64 and aarch64.
  ARCH   := -msse2 -mfpmath=sse
else
  CROSS  :=
  RUNNER :=
endif

CC     := $(CROSS)gcc
CXX    := $(CROSS)g++
AR     := $(CROSS)ar
NM     := $(CROSS)nm

WARN     := -Wall -Wextra -Werror -Wshadow -Wpointer-arith -Wstrict-prototypes \
            -Wmissing-prototypes -Wvla -Wundef
DEFS     := -DLRV_FLIGHT -D_POSIX_C_SOURCE=200809L -D_FILE_OFFSET_BITS=64
# Flight code (kernels/, src/, weights/) sees only its own folders: an
# #include of a platform/ or tests/ header from it does not compile.
INCS_FLIGHT := -Ikernels -Isrc -Iweights
INCS     := $(INCS_FLIGHT) -Iplatform -Itests
# Flight functions keep at most 4 KiB of stack each (scratch goes through
# the caller's buffers, README "Adding a kernel"): a larger frame is a
# compile error.  This bounds each frame, not a whole call chain (the
# deepest chains, sl_step down to a kernel, are a handful of frames).
# (Not under the sanitizers, whose redzones grow every frame.)
STACK_BOUND := 4096
ifeq ($(T),asan)
  FLIGHT_WARN :=
else
  FLIGHT_WARN := -Wstack-usage=$(STACK_BOUND)
endif
OPT      := -O2 -g -ffp-contract=off $(ARCH)
ifeq ($(T),asan)
  OPT    := -O1 -g -ffp-contract=off -fno-omit-frame-pointer
  SAN    := -fsanitize=address,undefined -fno-sanitize-recover=all
endif
CFLAGS_BASE := -std=c11 $(OPT) $(SAN) $(WARN) $(DEFS) -MMD -MP
CFLAGS   := $(CFLAGS_BASE) $(INCS)
CXXFLAGS := -std=c++17 $(OPT) $(SAN) -Wall -Wextra -Werror $(DEFS) $(INCS) -MMD -MP
LDFLAGS  := $(SAN)
# Tests link flight code through these wraps so the heap guard sees every
# allocation flight code makes (tests/lrv_heap_guard.c).
WRAP     := -Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc,--wrap=free

# ---- sources ---------------------------------------------------------------
# Flight code: kernels/ and src/ (programs' mains excluded: *_main.c).  A
# kernel's SIMD path files are built only for their target (lrv_simd.h):
# k_*_sse2.c and k_*_avx2.c on x86, k_*_neon.c on aarch64, by the compiler's
# target machine; on any other target only the portable C.
TARGET_ARCH_NAME := $(firstword $(subst -, ,$(shell $(CC) -dumpmachine 2>/dev/null)))
SIMD_X86     := $(wildcard kernels/*_sse2.c kernels/*_avx2.c)
SIMD_NEON    := $(wildcard kernels/*_neon.c)
ifneq ($(filter x86_64 i386 i486 i586 i686,$(TARGET_ARCH_NAME)),)
  SIMD_OFF   := $(SIMD_NEON)
else ifeq ($(TARGET_ARCH_NAME),aarch64)
  SIMD_OFF   := $(SIMD_X86)
else
  SIMD_OFF   := $(SIMD_X86) $(SIMD_NEON)
endif
FLIGHT_SRC   := $(filter-out %_main.c $(SIMD_OFF),$(wildcard kernels/*.c src/*.c weights/*.c))
# Portable platform code, built for every target: the log format.
PLAT_SRC     := $(filter-out %_main.c,$(wildcard platform/log/*.c))
# Host-only platform code: timing harness, benchmarks, the simulator, and
# the OpenCV image shim.
HOST_SRC     := $(filter-out %_main.c,$(wildcard platform/timing/*.c platform/bench/*.c platform/sim/*.c platform/eval/*.c platform/vis/*.c platform/nav/*.c))
HOST_CXX     := $(wildcard platform/cv/*.cpp platform/eigen/*.cpp)
TEST_SRC     := $(wildcard tests/test_*.c)
TEST_SUPPORT := tests/lrv_heap_guard.c tests/lrv_lsan_suppressions.c
# Tests that need host-only libraries (OSMesa, libccd, OpenCV); never built
# for the cross targets.  Named test_sim_*.c or test_host_*.c.
HOST_ONLY_TESTS := $(wildcard tests/test_sim_*.c tests/test_host_*.c)

obj = $(patsubst %.c,$(OUT)/obj/%.o,$(patsubst %.cpp,$(OUT)/obj/%.o,$(1)))

FLIGHT_LIB := $(OUT)/lib/liblrv_flight.a
PLAT_LIB   := $(OUT)/lib/liblrv_platform.a
HOST_LIB   := $(OUT)/lib/liblrv_host.a

ifeq ($(T),host)
  TESTS := $(patsubst tests/%.c,$(OUT)/tests/%,$(TEST_SRC))
else ifeq ($(T),asan)
  TESTS := $(patsubst tests/%.c,$(OUT)/tests/%,$(TEST_SRC))
else
  TESTS := $(patsubst tests/%.c,$(OUT)/tests/%,$(filter-out $(HOST_ONLY_TESTS),$(TEST_SRC)))
endif

PKG_OPENCV := $(shell pkg-config --cflags --libs opencv4 2>/dev/null)
PKG_EIGEN_CFLAGS := $(shell pkg-config --cflags eigen3 2>/dev/null)
LIBS_PLAT  := -lccd -lzstd -lm
LIBS_TEST  := -lcmocka -lccd -lzstd -lm
LIBS_HOST  := $(shell pkg-config --libs osmesa 2>/dev/null) -lccd $(PKG_OPENCV) -lz

PROGRAMS := $(BIN)/lrv-log $(BIN)/lrv-timing $(BIN)/lrv-bench $(BIN)/lrv-sim $(BIN)/lrv-simcheck $(BIN)/lrv-simmap \
            $(BIN)/lrv-supervise $(BIN)/lrv-stereo $(BIN)/lrv-dataset $(BIN)/lrv-replay $(BIN)/lrv-drive \
            $(BIN)/lrv-objrender

# ---- top-level targets -----------------------------------------------------
.PHONY: all deps deps-cross test check-tests asan cross cross-aarch64 cross-i686 \
        bench timing fuzz simcheck supcheck replaycheck decompose eval courses ram ram-images weights deps-train sheets install clean help run \
        drlim

help:
	@echo "make run        log a held-out world, replay the long-range slow loop on it, print its error"
	@echo "make test       install missing packages, build, run every CMocka suite"
	@echo "make asan       the suite under AddressSanitizer + UBSan"
	@echo "make cross      the suite cross-built for aarch64 and i686, run under qemu"
	@echo "make bench      benchmarks: lrv vs reference, side by side, medians"
	@echo "make timing     timing budget report -> build/timing.md"
	@echo "make fuzz       fuzz targets, FUZZ_SECONDS=$(FUZZ_SECONDS) each"
	@echo "make simcheck   simulator realism report -> build/simcheck.md"
	@echo "make weights    datasets from training-seed simulator logs; RBF centres, the conv extractor (PyTorch)"
	@echo "                and their W0s -> weights/, tests/golden_conv_sup.h"
	@echo "make supcheck   stereo supervisor vs ground truth, held-out worlds -> build/supcheck/supcheck.md"
	@echo "make replaycheck long-range classifier vs ground truth, held-out worlds -> build/replaycheck/replaycheck.md"
	@echo "make decompose  where the classifier's error comes from, training-seed validation worlds -> build/decompose/"
	@echo "make courses    every course of the held-out worlds driven closed loop, long range on and off (fig. 6.15) -> build/courses/"
	@echo "make eval       every feature extractor vs ground truth on held-out worlds (seed fig. 6.2, 6.3) -> build/eval/"
	@echo "make ram        static RAM of one eye's slow loop and of each navigation module (host, aarch64) -> build/ram.md"
	@echo "make sheets     one contact sheet per biome -> build/sheets/"
	@echo "make drlim      the seed's DrLIM experiments: digits, faces, a rendered object -> build/drlim/"
	@echo "make install    programs into PREFIX=$(PREFIX)/bin"
	@echo "make deps       install missing Debian packages (root); deps-train adds PyTorch for make weights"

deps:
	@scripts/deps.sh

deps-cross:
	@scripts/deps.sh --cross

deps-train:
	@scripts/deps.sh --train

all: deps
	@$(MAKE) --no-print-directory T=host programs

programs: $(PROGRAMS)

test: deps deps-train
	@$(MAKE) --no-print-directory T=host programs check-tests

# The Middlebury data the host suites test on: LRV_DATA, else ../shared/data
# beside the repository, else /work/shared/data; suites skip (and say so) if
# none exists.
LRV_DATA ?= $(firstword $(wildcard ../shared/data /work/shared/data))
export LRV_DATA
# Builds this configuration's tests and runs them all.
check-tests: $(TESTS) $(FLIGHT_LIB) $(OUT)/obj/tests/heap_symbol_probe.o
	@NM=$(NM) PROBE_OBJ=$(OUT)/obj/tests/heap_symbol_probe.o \
	    INCLUDE_PROBE_FLIGHT="$(CC) $(filter-out -MMD -MP,$(CFLAGS_BASE)) $(INCS_FLIGHT) -fsyntax-only tests/flight_include_probe.c" \
	    INCLUDE_PROBE_HOST="$(CC) $(filter-out -MMD -MP,$(CFLAGS)) -fsyntax-only tests/flight_include_probe.c" \
	    $(if $(filter host,$(T)),DRLIM_CHECK="/usr/bin/python3 scripts/drlim/quickcheck.py") \
	    scripts/run_tests.sh "$(T)" "$(OUT)/tests" "$(RUNNER)" \
	    $(call obj,$(FLIGHT_SRC))

asan: deps
	@$(MAKE) --no-print-directory T=asan check-tests

cross: deps deps-cross
	@$(MAKE) --no-print-directory T=aarch64 check-tests
	@$(MAKE) --no-print-directory T=i686 check-tests

cross-aarch64: deps deps-cross
	@$(MAKE) --no-print-directory T=aarch64 check-tests

cross-i686: deps deps-cross
	@$(MAKE) --no-print-directory T=i686 check-tests

bench: all
	@$(BIN)/lrv-bench

timing: all
	@$(BIN)/lrv-timing --report $(BUILD)/timing.md

# Simulator realism figures (StereoBM by surface, colour-histogram classifier).
simcheck: all
	@$(BIN)/lrv-simcheck -o $(BUILD)/simcheck.md && echo "simcheck: wrote $(BUILD)/simcheck.md"

# Training datasets from simulator logs of training seeds (never the held-out
# 9000+), then the RBF centres and the five convolutional extractors (seed
# figure 6.2: supervised, auto-encoder, auto-encoder fine-tuned, DrLIM, DrLIM
# fine-tuned), each with its default weights W0, in weights/ (deterministic:
# git diff stays clean).  Datasets: seeds 1-3 (3 the validation split) and
# 4-12, 16 frames a log; seeds 13-14, 48 frames, whose co-located pairs at
# least 3 s apart see a spot again at about half the range (DrLIM's scale
# change).  The extractors train two at a time (one thread each); each one's
# progress lines carry its name, its whole log is build/train_work/<m>.log.
BIOMES := meadow forest scrub park hills
CONV_METHODS := sup ae-ft drlim-ft ae drlim
PAIR_ARGS := --pairs 2000 --pair-radius 1
LONG_PAIR_ARGS := --pairs 8000 --pair-radius 1 --pair-min-dt 3
CONV_DATASETS = $(foreach d,datasets datasets_conv datasets_long,$(addprefix $(BUILD)/$(d)/,$(BIOMES)))
weights: all deps-train
	@DATASET_ARGS="$(PAIR_ARGS)" scripts/make_datasets.sh $(BUILD)/datasets
	@/usr/bin/python3 scripts/train_weights.py $(addprefix $(BUILD)/datasets/,$(BIOMES))
	@SEEDS="4 5 6 7 8 9 10 11 12" DATASET_ARGS="$(PAIR_ARGS)" scripts/make_datasets.sh $(BUILD)/datasets_conv
	@SEEDS="13 14" FRAMES=48 DATASET_ARGS="$(LONG_PAIR_ARGS)" scripts/make_datasets.sh $(BUILD)/datasets_long
	@scripts/train_all.sh $(CONV_METHODS) -- $(CONV_DATASETS) -- --golden 32
# The stereo supervisor against ground truth on held-out worlds of every biome.
supcheck: all
	@scripts/supcheck.sh $(BUILD)/supcheck

# The long-range classifier against ground truth on held-out worlds of every
# biome, both extractors, online and fixed W0, and the adaptation runs.
replaycheck: all
	@scripts/replaycheck.sh $(BUILD)/replaycheck

# Issue 15: the classifier's error split into window resolution, features and
# online classifier, label coverage, label noise, online learning, settings
# and the painting rule, on training-seed validation worlds (never held out).
decompose: all deps-train
	@scripts/decompose.sh $(BUILD)/decompose

# Seed figures 6.2 and 6.3: every extractor (and DrLIM fine-tuned with fixed
# W0, and the stereo labels) against ground truth on the held-out worlds.
eval: all deps-train
	@scripts/eval.sh $(BUILD)/eval

# Static RAM of the slow loop: size(1) of a minimal flight image of one eye
# against the same image without it (platform/ram/lrv_ram_image.c).
RAM_IMAGES := $(OUT)/ram/lrv_ram_image $(OUT)/ram/lrv_ram_baseline $(OUT)/ram/lrv_ram_nav
ram-images: $(RAM_IMAGES)
$(OUT)/ram/lrv_ram_nav: $(OUT)/obj/platform/ram/lrv_ram_nav.o $(FLIGHT_LIB)
	@mkdir -p $(@D)
	$(CC) $(LDFLAGS) $^ -o $@ -lccd -lm
$(OUT)/ram/lrv_ram_image: $(OUT)/obj/platform/ram/lrv_ram_image.o $(FLIGHT_LIB)
	@mkdir -p $(@D)
	$(CC) $(LDFLAGS) $^ -o $@ -lm
$(OUT)/ram/lrv_ram_baseline: platform/ram/lrv_ram_image.c
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) -DLRV_RAM_BASELINE $< -o $@
ram: all
	@$(MAKE) --no-print-directory T=host ram-images
	@if command -v aarch64-linux-gnu-gcc >/dev/null; then $(MAKE) --no-print-directory T=aarch64 ram-images; fi
	@scripts/ram.sh $(BUILD) > $(BUILD)/ram.md && cat $(BUILD)/ram.md

# The seed's chapters 2 and 3: DrLIM on MNIST digits (shifted, with prior
# knowledge), on an object rendered under changing light (lrv-objrender),
# and face verification on the AT&T faces; plots and drlim.md in build/drlim/
# (scripts/drlim/, docs/drlim.md).  SEED picks the splits and weights.
drlim: all deps-train
	@SEED=$(or $(SEED),1) nice -n 10 scripts/drlim/run.sh $(BUILD)/drlim

# One contact sheet per biome into build/sheets/ (the README's are in docs/sim/).
sheets: all
	@scripts/sheets.sh build/sheets

fuzz: deps
	@FUZZ_SECONDS=$(FUZZ_SECONDS) scripts/fuzz.sh

# The main job: a log of a held-out world (never used for training) and the
# long-range slow loop replayed on it: the error summary, the triptychs and
# a contact sheet of the log.
RUN_DIR := $(BUILD)/run
RUN_BIOME ?= forest
RUN_SEED ?= 9002
RUN_FRAMES ?= 30
RUN_LOG := $(RUN_DIR)/$(RUN_BIOME)-$(RUN_SEED).lrv
run: all
	@mkdir -p $(RUN_DIR)
	@$(BIN)/lrv-sim log --biome $(RUN_BIOME) --seed $(RUN_SEED) --frames $(RUN_FRAMES) --no-low-res -o $(RUN_LOG)
	@$(BIN)/lrv-log sheet $(RUN_LOG) -o $(RUN_DIR)/$(RUN_BIOME)-$(RUN_SEED)-sheet.png --frames 4
	@rm -rf $(RUN_DIR)/replay && mkdir -p $(RUN_DIR)/replay
	@$(BIN)/lrv-replay $(RUN_LOG) --quiet --png $(RUN_DIR)/replay --json $(RUN_DIR)/replay.json
	@echo "make run: log $(RUN_LOG) ($$(du -h $(RUN_LOG) | cut -f1)), contact sheet $(RUN_DIR)/$(RUN_BIOME)-$(RUN_SEED)-sheet.png"
	@echo "          triptychs (input | stereo labels | classifier) $(RUN_DIR)/replay/, summary $(RUN_DIR)/replay.json"

# The seed's figure 6.15: every course of the held-out worlds driven closed
# loop with long-range vision on and off (scripts/courses.sh; COURSES,
# JOBS, TIME_LIMIT, PNG_EVERY as it says) -> build/courses/courses.md.
courses: all
	@scripts/courses.sh $(BUILD)/courses

install: all
	install -d $(DESTDIR)$(PREFIX)/bin
	install -m 755 $(PROGRAMS) $(DESTDIR)$(PREFIX)/bin/

clean:
	rm -rf $(BUILD)

# ---- rules -----------------------------------------------------------------
$(OUT)/obj/%.o: %.c
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) -c $< -o $@

# Flight objects: the flight-only include path.
$(OUT)/obj/kernels/%.o: kernels/%.c
	@mkdir -p $(@D)
	$(CC) $(CFLAGS_BASE) $(FLIGHT_WARN) $(INCS_FLIGHT) -c $< -o $@
$(OUT)/obj/src/%.o: src/%.c
	@mkdir -p $(@D)
	$(CC) $(CFLAGS_BASE) $(FLIGHT_WARN) $(INCS_FLIGHT) -c $< -o $@
$(OUT)/obj/weights/%.o: weights/%.c
	@mkdir -p $(@D)
	$(CC) $(CFLAGS_BASE) $(FLIGHT_WARN) $(INCS_FLIGHT) -c $< -o $@

$(OUT)/obj/%.o: %.cpp
	@mkdir -p $(@D)
	$(CXX) $(CXXFLAGS) $(shell pkg-config --cflags opencv4) $(PKG_EIGEN_CFLAGS) -c $< -o $@

$(FLIGHT_LIB): $(call obj,$(FLIGHT_SRC))
	@mkdir -p $(@D)
	rm -f $@ && $(AR) rcs $@ $^

$(PLAT_LIB): $(call obj,$(PLAT_SRC))
	@mkdir -p $(@D)
	rm -f $@ && $(AR) rcs $@ $^

$(HOST_LIB): $(call obj,$(HOST_SRC) $(HOST_CXX))
	@mkdir -p $(@D)
	rm -f $@ && $(AR) rcs $@ $^

$(OUT)/tests/%: $(OUT)/obj/tests/%.o $(call obj,$(TEST_SUPPORT)) $(PLAT_LIB) $(FLIGHT_LIB)
	@mkdir -p $(@D)
	$(CC) $(LDFLAGS) $(WRAP) $^ -o $@ $(LIBS_TEST)

# Host-only tests link the host library (simulator, OpenCV shim) with g++.
HOST_TEST_LINK = $(CXX) $(LDFLAGS) $(WRAP) $^ -o $@ $(LIBS_TEST) $(LIBS_HOST)
$(OUT)/tests/test_sim_%: $(OUT)/obj/tests/test_sim_%.o $(call obj,$(TEST_SUPPORT)) $(HOST_LIB) $(PLAT_LIB) $(FLIGHT_LIB)
	@mkdir -p $(@D)
	$(HOST_TEST_LINK)

$(OUT)/tests/test_host_%: $(OUT)/obj/tests/test_host_%.o $(call obj,$(TEST_SUPPORT)) $(HOST_LIB) $(PLAT_LIB) $(FLIGHT_LIB)
	@mkdir -p $(@D)
	$(HOST_TEST_LINK)

# Host programs link the C++ OpenCV shim, so they link with g++.
HOST_LINK = $(CXX) $(LDFLAGS) $^ -o $@ $(LIBS_PLAT) $(LIBS_HOST)

# The timing fixture uses the trained conv weights when the tree has them (__has_include).
$(OUT)/obj/platform/timing/lrv_timing_convweights.o: $(wildcard weights/conv_sup.h weights/w0_conv.h)

$(BIN)/lrv-log: $(OUT)/obj/platform/log/lrv_log_main.o $(HOST_LIB) $(PLAT_LIB) $(FLIGHT_LIB)
	@mkdir -p $(@D)
	$(HOST_LINK)

$(BIN)/lrv-timing: $(OUT)/obj/platform/timing/lrv_timing_main.o $(HOST_LIB) $(PLAT_LIB) $(FLIGHT_LIB)
	@mkdir -p $(@D)
	$(HOST_LINK)

$(BIN)/lrv-sim: $(OUT)/obj/platform/sim/lrv_sim_main.o $(HOST_LIB) $(PLAT_LIB) $(FLIGHT_LIB)
	@mkdir -p $(@D)
	$(HOST_LINK)

$(BIN)/lrv-simcheck: $(OUT)/obj/platform/eval/lrv_simcheck_main.o $(HOST_LIB) $(PLAT_LIB) $(FLIGHT_LIB)
	@mkdir -p $(@D)
	$(HOST_LINK)

$(BIN)/lrv-simmap: $(OUT)/obj/platform/sim/sim_world_map_main.o $(HOST_LIB) $(PLAT_LIB) $(FLIGHT_LIB)
	@mkdir -p $(@D)
	$(HOST_LINK)

$(BIN)/lrv-replay: $(OUT)/obj/platform/tools/lrv_replay_main.o $(HOST_LIB) $(PLAT_LIB) $(FLIGHT_LIB)
	@mkdir -p $(@D)
	$(HOST_LINK)

$(BIN)/lrv-objrender: $(OUT)/obj/platform/tools/lrv_objrender_main.o $(HOST_LIB) $(PLAT_LIB) $(FLIGHT_LIB)
	@mkdir -p $(@D)
	$(HOST_LINK)

$(BIN)/lrv-drive: $(OUT)/obj/platform/tools/lrv_drive_main.o $(HOST_LIB) $(PLAT_LIB) $(FLIGHT_LIB)
	@mkdir -p $(@D)
	$(HOST_LINK)

# lrv-dataset is one program in several files, one a job (platform/tools/lrv_dataset.h).
DATASET_SRC := $(wildcard platform/tools/lrv_dataset_*.c) platform/tools/lrv_npy.c
$(BIN)/lrv-dataset: $(call obj,$(DATASET_SRC)) $(HOST_LIB) $(PLAT_LIB) $(FLIGHT_LIB)
	@mkdir -p $(@D)
	$(HOST_LINK)

$(BIN)/lrv-stereo: $(OUT)/obj/platform/tools/lrv_stereo_main.o $(HOST_LIB) $(PLAT_LIB) $(FLIGHT_LIB)
	@mkdir -p $(@D)
	$(HOST_LINK)

$(BIN)/lrv-supervise: $(OUT)/obj/platform/tools/lrv_supervise_main.o $(HOST_LIB) $(PLAT_LIB) $(FLIGHT_LIB)
	@mkdir -p $(@D)
	$(HOST_LINK)

$(BIN)/lrv-bench: $(OUT)/obj/platform/bench/lrv_bench_main.o $(HOST_LIB) $(PLAT_LIB) $(FLIGHT_LIB)
	@mkdir -p $(@D)
	$(HOST_LINK)

-include $(shell find $(OUT)/obj -name '*.d' 2>/dev/null)
