# the BMCD engine (splitting of locked edges, placing Voronoi centres) is 2d-bmcdt's
2d-refine_SHARED_SRC := plugins/2d-bmcdt/2d-bmcdt_engine.c
$(eval $(call nof_plugin,2d-refine))
