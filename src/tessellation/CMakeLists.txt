# The Tessellation (cells of a region with their shared edges) and its DualGraph: the data
# every partition method makes or reads (the CVT, a triangulation, MADD), in a library of
# their own so that a stage reading them does not depend on the one that made them.
add_library(paraquad_tessellation STATIC tessellation.cpp dual_graph.cpp)
target_link_libraries(paraquad_tessellation PUBLIC paraquad_core PRIVATE fmt::fmt)
