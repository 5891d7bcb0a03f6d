# Figures drawn with PLplot's svg and pngcairo drivers: the study's and a trial report's.
if(NOT TARGET PkgConfig::PLPLOT)
  pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET GLOBAL plplot)
endif()
haptel_core_library(haptel_plot plot_file.cpp)
target_link_libraries(haptel_plot PRIVATE PkgConfig::PLPLOT)
