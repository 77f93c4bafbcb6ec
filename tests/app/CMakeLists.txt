futureloc_add_test(app cli DEPS futureloc::core)
futureloc_add_test(app bad_input DEPS futureloc::scenes)
