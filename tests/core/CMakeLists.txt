futureloc_add_test(core random DEPS futureloc::core)
futureloc_add_test(core file_io DEPS futureloc::core)
futureloc_add_test(core camera DEPS futureloc::core)
futureloc_add_test(core geometry DEPS futureloc::core)
