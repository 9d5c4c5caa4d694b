# node creation (weights, corner rule) is 2d-noffset's; the labelled CDT of the boundary
# grid is 2d-cdt's
2d-reconnect_SHARED_SRC := plugins/2d-noffset/2d-noffset_image.c plugins/2d-cdt/2d-cdt_build.c
$(eval $(call nof_plugin,2d-reconnect))
