haptel_add_test(test_config SOURCES test_config.cpp LIBRARIES haptel_config)
