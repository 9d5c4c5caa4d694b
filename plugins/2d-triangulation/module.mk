$(eval $(call nof_plugin,2d-triangulation))
# the exact conflict tests and the Alternating Digital Tree are shared with 2d-noffset
2d-triangulation_SHARED := $(BUILD)/obj/plugins/2d-noffset/2d-noffset_geom.pic.o \
                           $(BUILD)/obj/plugins/2d-noffset/2d-noffset_adt.pic.o
$(BUILD)/plugins/2d-triangulation.so: $(2d-triangulation_SHARED)
$(2d-triangulation_TESTS): $(2d-triangulation_SHARED)
