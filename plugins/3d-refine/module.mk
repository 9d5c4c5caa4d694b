$(eval $(call nof_plugin,3d-refine))
