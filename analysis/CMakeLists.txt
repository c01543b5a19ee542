# analysis/: probes, coarse-graining, curves and figure scripts; reads run directories and plain
# arrays, never solver internals.
add_library(focusjet_analysis STATIC coarse_grain.cpp h5read.cpp field_compare.cpp)
target_link_libraries(focusjet_analysis PUBLIC focusjet_common)
