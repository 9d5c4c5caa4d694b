$(eval $(call nof_plugin,2d-refine-curvature))
# shares the boundary-grid engine of 2d-boundary (splitting, balancing)
$(BUILD)/plugins/2d-refine-curvature.so $(2d-refine-curvature_TESTS): \
    $(BUILD)/obj/plugins/2d-boundary/2d-boundary_grid.pic.o
