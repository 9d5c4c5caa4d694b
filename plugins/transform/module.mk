$(eval $(call nof_plugin,transform))
