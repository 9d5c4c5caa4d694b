# noffset — non-recursive build.  `make` builds the host, its library and every plugin;
# `make test`, `make bench`, `make demo`, `make install PREFIX=... DESTDIR=...`.
# A sanitizer build goes to its own tree:  make SAN=1 test   (BUILD defaults to build-asan)

PREFIX ?= /usr/local
DESTDIR ?=
SAN ?= 0
ifeq ($(SAN),1)
BUILD ?= build-asan
SANFLAGS := -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined
else
BUILD ?= build
SANFLAGS :=
endif

CC ?= cc
OPT ?= -O2 -g
WARN := -Wall -Wextra -Wshadow -Wstrict-prototypes -Wmissing-prototypes -Wno-unused-parameter -Wno-format-truncation
CFLAGS ?= $(OPT)
ALL_CFLAGS_VERSION = -DNOF_VERSION_STRING=\"$(VERSION)\"
ALL_CFLAGS := -std=c11 -D_POSIX_C_SOURCE=200809L -D_DEFAULT_SOURCE $(WARN) $(CFLAGS) $(SANFLAGS) \
              -Iinclude -Iframework -MMD -MP
LDFLAGS ?=
ALL_LDFLAGS := $(LDFLAGS) $(SANFLAGS)
HOST_LIBS := -lltdl -lcjson -lm
TEST_LIBS := -lcmocka -lgmp

VERSION := $(shell cat VERSION 2>/dev/null || echo 0.0.0)

.PHONY: all test unit-test bench demo install clean docs
all:

# ---- dependencies: checked (and installed when root) once, before anything is built,
# so a missing package is named instead of failing as a cryptic compiler error ----
ifeq ($(filter clean,$(MAKECMDGOALS)),)
DEPS_GOAL := $(if $(filter bench,$(MAKECMDGOALS)),bench,$(if $(filter test unit-test,$(MAKECMDGOALS)),test,build))
DEPS_STATUS := $(shell ./tests/tools/check-deps.sh $(DEPS_GOAL) >&2; echo $$?)
ifneq ($(DEPS_STATUS),0)
$(error missing dependencies (see above))
endif
endif

# ---- framework: libnoffset.a (all of framework/ but the CLI) and the noffset binary ----
include framework/module.mk

# ---- plugins: one folder each, with a three-line module.mk ----
# A plugin that shares code with another sets <name>_SHARED_SRC (source files of the other
# folder) before the $(eval $(call nof_plugin,<name>)) line: one copy of the logic, compiled
# into both shared objects.
PLUGINS :=
define nof_plugin
PLUGINS += $(1)
$(1)_SRC := $$(filter-out plugins/$(1)/test_%.c,$$(wildcard plugins/$(1)/*.c)) $$($(1)_SHARED_SRC)
$(1)_OBJ := $$(patsubst %.c,$(BUILD)/obj/%.pic.o,$$($(1)_SRC))
$(BUILD)/plugins/$(1).so: $$($(1)_OBJ)
	@mkdir -p $$(@D)
	$$(CC) -shared $$(ALL_LDFLAGS) -Wl,--no-undefined -o $$@.tmp $$^ -lm $$($(1)_LIBS) && mv -f $$@.tmp $$@
all: $(BUILD)/plugins/$(1).so
$(1)_TESTS := $$(patsubst plugins/$(1)/%.c,$(BUILD)/tests/plugins/$(1)/%,$$(wildcard plugins/$(1)/test_*.c))
$(BUILD)/tests/plugins/$(1)/%: plugins/$(1)/%.c $$($(1)_OBJ) $(LIBNOFFSET)
	@mkdir -p $$(@D)
	$$(CC) $$(ALL_CFLAGS) -Iplugins/$(1) -o $$@ $$^ $$(ALL_LDFLAGS) $(HOST_LIBS) $(TEST_LIBS)
UNIT_TESTS += $$($(1)_TESTS)
endef
include $(sort $(wildcard plugins/*/module.mk))

$(BUILD)/obj/%.pic.o: %.c
	@mkdir -p $(@D)
	$(CC) $(ALL_CFLAGS) -fPIC -fvisibility=hidden -c -o $@ $<

$(BUILD)/obj/%.o: %.c
	@mkdir -p $(@D)
	$(CC) $(ALL_CFLAGS) -c -o $@ $<

# ---- tests ----
include tests/module.mk

-include $(shell find $(BUILD)/obj -name '*.d' 2>/dev/null)

clean:
	rm -rf build build-asan

# ---- install: binary, plugins, public headers, pkg-config file, pipelines, docs ----
BINDIR := $(DESTDIR)$(PREFIX)/bin
PLUGINDIR := $(DESTDIR)$(PREFIX)/lib/noffset/plugins
INCDIR := $(DESTDIR)$(PREFIX)/include/noffset
PCDIR := $(DESTDIR)$(PREFIX)/lib/pkgconfig
SHAREDIR := $(DESTDIR)$(PREFIX)/share/noffset
DOCDIR := $(DESTDIR)$(PREFIX)/share/doc/noffset

$(BUILD)/noffset.pc: noffset.pc.in VERSION
	@mkdir -p $(@D)
	sed -e 's|@PREFIX@|$(PREFIX)|g' -e 's|@VERSION@|$(VERSION)|g' $< > $@

install: all $(BUILD)/noffset.pc
	install -d $(BINDIR) $(PLUGINDIR) $(INCDIR) $(PCDIR) $(SHAREDIR)/pipelines $(SHAREDIR)/geometry $(DOCDIR)
	install -m 755 $(NOFFSET_BIN) $(BINDIR)/noffset
	install -m 755 $(foreach p,$(PLUGINS),$(BUILD)/plugins/$(p).so) $(PLUGINDIR)/
	install -m 644 include/noffset/*.h $(INCDIR)/
	install -m 644 $(BUILD)/noffset.pc $(PCDIR)/noffset.pc
	install -m 644 pipelines/*.json $(SHAREDIR)/pipelines/
	install -m 644 pipelines/geometry/* $(SHAREDIR)/geometry/
	install -m 644 docs/*.md $(DOCDIR)/

# ---- demo: the best shipped pipeline on a shipped example ----
DEMO_PIPELINE ?= $(firstword $(wildcard pipelines/2d-noffset.json pipelines/2d-isotropic.json))
DEMO_GEOMETRY ?= pipelines/geometry/trench-igbt.poly
demo: all
	@mkdir -p $(BUILD)/demo
	$(NOFFSET_BIN) run $(DEMO_PIPELINE) -i $(DEMO_GEOMETRY) -o $(BUILD)/demo/trench-igbt.msh --report $(BUILD)/demo/report.json
	$(NOFFSET_BIN) check $(BUILD)/demo/trench-igbt.msh --geometry $(DEMO_GEOMETRY)

# ---- docs/plugins.md is generated from the plugins' own declarations ----
docs: all
	@./tests/tools/gen-plugin-docs.sh $(NOFFSET_BIN) > docs/plugins.md.tmp && mv docs/plugins.md.tmp docs/plugins.md
	@echo "docs/plugins.md regenerated"
