# framework/<module>/*.c -> libnoffset.a; framework/cli/*.c -> the noffset binary.
FW_SRC := $(filter-out framework/cli/%,$(wildcard framework/*/*.c))
FW_OBJ := $(patsubst %.c,$(BUILD)/obj/%.o,$(FW_SRC))
CLI_SRC := $(wildcard framework/cli/*.c)
CLI_OBJ := $(patsubst %.c,$(BUILD)/obj/%.o,$(CLI_SRC))
LIBNOFFSET := $(BUILD)/lib/libnoffset.a
NOFFSET_BIN := $(BUILD)/bin/noffset

$(LIBNOFFSET): $(FW_OBJ)
	@mkdir -p $(@D)
	rm -f $@.tmp
	ar rcs $@.tmp $^ && mv -f $@.tmp $@

$(NOFFSET_BIN): $(CLI_OBJ) $(LIBNOFFSET)
	@mkdir -p $(@D)
	$(CC) $(ALL_LDFLAGS) -o $@.tmp $^ $(HOST_LIBS) && mv -f $@.tmp $@

all: $(NOFFSET_BIN)

# the CLI reports the release version
$(CLI_OBJ): ALL_CFLAGS += $(ALL_CFLAGS_VERSION)
