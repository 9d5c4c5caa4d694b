$(eval $(call nof_plugin,2d-cdt))
