# the BMCD engine of 2d-bmcdt leaves the mesh triangulated after the points are added
2d-quadtree_SHARED_SRC := plugins/2d-bmcdt/2d-bmcdt_engine.c
$(eval $(call nof_plugin,2d-quadtree))
