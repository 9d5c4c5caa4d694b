# the exact conflict tests and the Alternating Digital Tree are 2d-noffset's
2d-triangulation_SHARED_SRC := plugins/2d-noffset/2d-noffset_geom.c plugins/2d-noffset/2d-noffset_adt.c
$(eval $(call nof_plugin,2d-triangulation))
