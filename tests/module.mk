# Unit tests (cmocka): tests/unit/test_*.c and plugins/<name>/test_*.c.
# Fixture plugins for the ABI tests: tests/abi/*.c -> $(BUILD)/tests/abi/*.so.
# Benchmarks: tests/bench/bench_*.c -> $(BUILD)/bench/*, run by tests/bench/run.sh.
UNIT_TESTS += $(patsubst tests/unit/%.c,$(BUILD)/tests/unit/%,$(wildcard tests/unit/test_*.c))

$(BUILD)/tests/unit/%: tests/unit/%.c $(LIBNOFFSET)
	@mkdir -p $(@D)
	$(CC) $(ALL_CFLAGS) -o $@ $^ $(ALL_LDFLAGS) $(HOST_LIBS) $(TEST_LIBS)

ABI_FIXTURES := $(patsubst tests/abi/%.c,$(BUILD)/tests/abi/%.so,$(wildcard tests/abi/*.c))
$(BUILD)/tests/abi/%.so: tests/abi/%.c
	@mkdir -p $(@D)
	$(CC) $(ALL_CFLAGS) -fPIC -fvisibility=hidden -shared -o $@ $< $(ALL_LDFLAGS) -lm

BENCHES := $(patsubst tests/bench/%.c,$(BUILD)/bench/%,$(wildcard tests/bench/bench_*.c))
$(BUILD)/bench/%: tests/bench/%.c $(LIBNOFFSET)
	@mkdir -p $(@D)
	$(CC) $(ALL_CFLAGS) -O3 -o $@ $^ $(ALL_LDFLAGS) $(HOST_LIBS) -lgmp

unit-test: all $(UNIT_TESTS)
	@BUILD=$(BUILD) ./tests/run.sh unit

test: all $(UNIT_TESTS) $(ABI_FIXTURES)
	@BUILD=$(BUILD) ./tests/run.sh all

bench: all $(BENCHES)
	@BUILD=$(BUILD) ./tests/bench/run.sh

# every unit test binary once under valgrind (memcheck, leaks are errors)
valgrind-test: all $(UNIT_TESTS)
	@BUILD=$(BUILD) VALGRIND=1 ./tests/run.sh unit
