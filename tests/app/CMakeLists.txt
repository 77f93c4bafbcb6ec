futureloc_add_test(app cli DEPS futureloc::core nlohmann_json::nlohmann_json)
futureloc_add_test(app bad_input DEPS futureloc::scenes)
futureloc_add_test(app predictor_commands DEPS futureloc_test_training nlohmann_json::nlohmann_json)
futureloc_add_test(app generate DEPS futureloc::core)
