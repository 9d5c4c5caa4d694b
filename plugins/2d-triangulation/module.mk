# the exact conflict tests and the box index (quadtree of union boxes) are 2d-noffset's
2d-triangulation_SHARED_SRC := plugins/2d-noffset/2d-noffset_geom.c plugins/2d-noffset/2d-noffset_boxes.c
$(eval $(call nof_plugin,2d-triangulation))
