# the BMCD engine (2d-bmcdt_engine.c) is compiled into 2d-refine as well
$(eval $(call nof_plugin,2d-bmcdt))
