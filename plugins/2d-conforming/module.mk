# the CDT construction and region labelling are 2d-cdt's
2d-conforming_SHARED_SRC := plugins/2d-cdt/2d-cdt_build.c
$(eval $(call nof_plugin,2d-conforming))
