# Onika runtime: static library + its own C unit tests (no compiler needed).
#   make          build/libonika_rt.a
#   make test     build and run the unit tests (prints "N passed, 0 failed")
#   make asan-test  same, with -fsanitize=address,undefined (in build/asan)
#   make tsan-test  same, with -fsanitize=thread (in build/tsan): must report no race
#   make demo     build/onk_demo: the stub program behind a generated-style main
#   make clean
AR      ?= ar
OPT     ?= -O2
# Always applied (a CFLAGS given on the command line adds to them):
ALL_CFLAGS = -std=c11 -Wall -Wextra -Werror $(OPT) $(CFLAGS) -Iinclude
LDLIBS  += -ljansson -lpthread -lm

BUILD   ?= build
SRCS    := $(wildcard src/*.c)
OBJS    := $(SRCS:src/%.c=$(BUILD)/obj/%.o)
LIB     := $(BUILD)/libonika_rt.a
TSRCS   := tests/test_main.c tests/stub_modules.c tests/stub_program.c
TOBJS   := $(TSRCS:tests/%.c=$(BUILD)/tobj/%.o)
# Test-only modules of the torn-read check (tests/parallel/modules) and the
# fault-injection module (modules/fault), built against hand-written ports
# headers (tests/ports) in the generated form.
PMODS   := ../tests/parallel/modules
PSRCS   := $(PMODS)/stamp_writer/stamp_writer.c $(PMODS)/stamp_checker/stamp_checker.c
POBJS   := $(BUILD)/tobj/stamp_writer.o $(BUILD)/tobj/stamp_checker.o $(BUILD)/tobj/fault.o
TOBJS   += $(POBJS)
TBIN    := $(BUILD)/onk_tests
# The operator's endpoint's own tests (sockets, JSON): a second binary.
SBIN    := $(BUILD)/onk_serve_tests
SOBJS   := $(BUILD)/tobj/test_serve.o $(BUILD)/tobj/stub_modules.o $(BUILD)/tobj/stub_program.o $(POBJS)
HDRS    := include/onika.h $(wildcard src/*.h)
THDRS   := $(HDRS) tests/stub.h tests/check.h tests/test_op.inc

.PHONY: all test asan-test tsan-test demo clean
all: $(LIB)
demo: $(DEMO)

$(BUILD)/obj/%.o: src/%.c $(HDRS)
	@mkdir -p $(dir $@)
	$(CC) $(ALL_CFLAGS) -c $< -o $@

$(LIB): $(OBJS)
	@mkdir -p $(dir $@)
	rm -f $@
	$(AR) rcs $@ $(OBJS)

$(BUILD)/tobj/%.o: tests/%.c $(THDRS)
	@mkdir -p $(dir $@)
	$(CC) $(ALL_CFLAGS) -Isrc -c $< -o $@

$(BUILD)/tobj/stamp_writer.o: $(PMODS)/stamp_writer/stamp_writer.c tests/ports/stamp_writer.ports.h include/onika.h
	@mkdir -p $(dir $@)
	$(CC) $(ALL_CFLAGS) -Itests/ports -c $< -o $@
$(BUILD)/tobj/stamp_checker.o: $(PMODS)/stamp_checker/stamp_checker.c tests/ports/stamp_checker.ports.h include/onika.h
	@mkdir -p $(dir $@)
	$(CC) $(ALL_CFLAGS) -Itests/ports -c $< -o $@

# The fault-injection module of the library (modules/fault), for the fault tests.
$(BUILD)/tobj/fault.o: ../modules/fault/fault.c tests/ports/fault.ports.h include/onika.h
	@mkdir -p $(dir $@)
	$(CC) $(ALL_CFLAGS) -Itests/ports -c $< -o $@

$(TBIN): $(TOBJS) $(LIB)
	$(CC) $(ALL_CFLAGS) -o $@ $(TOBJS) $(LIB) $(LDFLAGS) $(LDLIBS)

$(SBIN): $(SOBJS) $(LIB)
	$(CC) $(ALL_CFLAGS) -o $@ $(SOBJS) $(LIB) $(LDFLAGS) $(LDLIBS)

DEMO    := $(BUILD)/onk_demo
$(DEMO): $(BUILD)/tobj/stub_main.o $(BUILD)/tobj/stub_modules.o $(BUILD)/tobj/stub_program.o $(POBJS) $(LIB)
	$(CC) $(ALL_CFLAGS) -o $@ $(filter %.o,$^) $(LIB) $(LDFLAGS) $(LDLIBS)

test: $(TBIN) $(SBIN) $(DEMO)
	cd $(BUILD) && $(TEST_ENV) ./onk_tests && $(TEST_ENV) ./onk_serve_tests

asan-test:
	$(MAKE) BUILD=build/asan OPT="-O1 -g -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all" \
	  LDFLAGS="-fsanitize=address,undefined" test

# halt_on_error: any data race report fails the run.
tsan-test:
	$(MAKE) BUILD=build/tsan OPT="-O1 -g -fsanitize=thread -fno-omit-frame-pointer" \
	  LDFLAGS="-fsanitize=thread" TEST_ENV="TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1" test

clean:
	rm -rf build
