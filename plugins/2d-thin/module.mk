# the boundary-grid engine (incidence, splitting, balancing) is 2d-boundary's
2d-thin_SHARED_SRC := plugins/2d-boundary/2d-boundary_grid.c
$(eval $(call nof_plugin,2d-thin))
