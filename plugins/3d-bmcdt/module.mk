# the conforming surface recovery is 3d-deltri's (the Delaunay construction re-run)
3d-bmcdt_SHARED_SRC := plugins/3d-deltri/deltri_recover.c
$(eval $(call nof_plugin,3d-bmcdt))
