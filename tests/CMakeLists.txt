find_package(GTest REQUIRED)
include(GoogleTest)

# Debian's python3 (with numpy, meshio, matplotlib), not whatever python3 is first on PATH.
find_program(PARAQUAD_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
find_program(GMSH_EXECUTABLE gmsh REQUIRED)

# paraquad_add_gtest(NAME SOURCES... LIBS libs...): one GoogleTest binary, its tests
# registered with ctest one by one. Tests find bundled data through PARAQUAD_DATA_DIR.
function(paraquad_add_gtest name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main GTest::gmock)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE
    PARAQUAD_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
    PARAQUAD_TESTS_ROOT="${PROJECT_SOURCE_DIR}/tests"
    PARAQUAD_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
    PARAQUAD_BINARY="$<TARGET_FILE:paraquad>"
    PARAQUAD_PYTHON="${PARAQUAD_PYTHON}"
    GMSH_EXECUTABLE="${GMSH_EXECUTABLE}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

foreach(dir core region sizing quadmesh cvt partition pipeline io render cli api)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

# A development tool (tests/tools/diagnose_worst_quads.cpp: where a partitioned mesh's
# worst quads sit relative to the separators); built with the tests so that it keeps
# compiling, and run once on a small job so that it keeps working.
add_executable(diagnose_worst_quads tools/diagnose_worst_quads.cpp)
target_link_libraries(diagnose_worst_quads PRIVATE paraquad_pipeline)
add_test(NAME Tools.DiagnoseWorstQuads COMMAND diagnose_worst_quads builtin:key:400 4)
set_tests_properties(Tools.DiagnoseWorstQuads PROPERTIES TIMEOUT 300
                     PASS_REGULAR_EXPRESSION "pass 1 [(]relax 50 it.*SJ mean")

# The benchmark's own scripts (bench/): the Gmsh comparison's boundary for Gmsh.
add_test(NAME GmshGeo.HalvedChordsCrossAtAHook
         COMMAND ${PARAQUAD_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/bench/test_gmsh_geo.py
                 ${PROJECT_SOURCE_DIR}/bench ${GMSH_EXECUTABLE})
set_tests_properties(GmshGeo.HalvedChordsCrossAtAHook PROPERTIES TIMEOUT 300)

# The random coast sweep (bench/sweep.sh, issue 21): its generator's regions are valid and
# reproducible, and the sweep itself runs on three regions (all three methods, each mesh
# checked by tests/tools/check.py; fails on any run that is neither valid nor refused).
add_test(NAME CoastGen.RegionsAreValidAndReproducible
         COMMAND ${PARAQUAD_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/bench/test_coast_gen.py
                 ${PROJECT_SOURCE_DIR}/bench)
set_tests_properties(CoastGen.RegionsAreValidAndReproducible PROPERTIES TIMEOUT 300)
add_test(NAME Sweep.ThreeRandomCoasts
         COMMAND env COUNT=3 SEED0=1 BIN=$<TARGET_FILE:paraquad> bash bench/sweep.sh
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(Sweep.ThreeRandomCoasts PROPERTIES TIMEOUT 600)

# The coastal model grids (.gr3, .14, .2dm) read by an implementation of their own
# (tests/tools/model_grids.py, numpy) and UGRID (.nc) by netCDF4, against the .msh of the
# same run read by meshio.
add_test(NAME ModelGrids.IndependentReaderAgreesWithTheMsh
         COMMAND ${PARAQUAD_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/model_grids.py
                 $<TARGET_FILE:paraquad> ${CMAKE_CURRENT_BINARY_DIR}/model_grids
                 builtin:pipe:800 -k 6 --cells 800)
set_tests_properties(ModelGrids.IndependentReaderAgreesWithTheMsh PROPERTIES TIMEOUT 300)

# The sweep's findings fixed, replayed (bench/sweep_findings/README.md): seed 82 exited 3
# for every method (a kept channel side facing a resampled one), seed 109 left a boundary
# vertex 20 m off the input at k = 64 (a part touching the coast along one stretch between
# two separators had no ring for it, and its parity split fell back to the chord's midpoint);
# seed 917 left a separator end 31.7 m off the input at k = 16 (its nearest input point had
# no room, 8.6 m from the chord's end: an input vertex between is taken instead); seed 960
# exited 3 at k = 64 (a junction of three curves 4.7 m off the coast: the part between two
# of its curves a 4.5-degree needle; the junction now moves onto the coast), and so did 1455;
# seed 768 exited 3 at k = 16 and 64 (a curve's first chord 0.11 m from a coast vertex at
# h = 452, a needle: the end now moves onto that vertex); seed 1437 left an end 6 m off the
# input at k = 64 (no room on the input: it now moves onto a coast vertex at 10.6 degrees);
# seed 1687 left a parity split 16.7 m off the input at k = 64 (the input zigzags across the
# prepared chord, so no point of its middle half was clear: the clear point nearest the
# middle is taken now); seed 1658 exited 3 at k = 64 (part 63 touched the coast along 3.7 cm
# between two separator ends: the second end now moves onto the coast vertex too).
add_test(NAME Sweep.FixedFindingsStayFixed
         COMMAND env SEEDS=82\ 109\ 768\ 917\ 960\ 1437\ 1455\ 1658\ 1687 BIN=$<TARGET_FILE:paraquad> bash bench/sweep.sh
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(Sweep.FixedFindingsStayFixed PROPERTIES TIMEOUT 600)
# With --seamless, seed 28 exited 3 at k = 64 (session 22: a curve laid odd between two
# coastal parts, one of which had lost its only region segment to a snap, so no parity
# split could even it; the subregions are now built again with every curve even).
add_test(NAME Sweep.SeamlessSeed28OddPartWithoutRegionSegment
         COMMAND env SEEDS=28 METHODS=64 MESH_ARGS=--seamless BIN=$<TARGET_FILE:paraquad> bash bench/sweep.sh
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(Sweep.SeamlessSeed28OddPartWithoutRegionSegment PROPERTIES TIMEOUT 300)
# Issue 21, item 4, on the generated skerry coast (1 000 islands) at h = 45: the partitioned
# mesh's worst quad within 0.05 of the sequential mesh's (0.391) at k = 16 and 64. It was
# 0.113 and 0.058 while separator ends whose first chord left the coast at under 15 degrees
# were never turned onto its normal (skerry_separator_runs_along_the_coast: a 3-degree
# needle 90 m long between a separator and a coast segment).
add_test(NAME WorstQuad.SkerryCoastWithin005OfSequential
         COMMAND env REGIONS=skerry45 KS=16\ 64 MAX_DROP=0.05 BIN=$<TARGET_FILE:paraquad>
                 bash bench/worst_quad.sh
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(WorstQuad.SkerryCoastWithin005OfSequential PROPERTIES TIMEOUT 600)
add_test(NAME ModelGrids.OpenMarkerSegmentsAgreeWithTheMsh
         COMMAND ${PARAQUAD_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/model_grids.py
                 $<TARGET_FILE:paraquad> ${CMAKE_CURRENT_BINARY_DIR}/model_grids_open
                 ${CMAKE_CURRENT_SOURCE_DIR}/io/data/open_channel.poly --size 10 -k 4
                 --open-marker 2)
set_tests_properties(ModelGrids.OpenMarkerSegmentsAgreeWithTheMsh PROPERTIES TIMEOUT 300)
# UGRID with a CRS (a made-up bay in EPSG:6372): the grid-mapping variable, and the
# coordinates of a projected CRS (millions of metres) through every format.
add_test(NAME ModelGrids.UgridWithACrsAgreesWithTheMsh
         COMMAND ${PARAQUAD_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/model_grids.py
                 $<TARGET_FILE:paraquad> ${CMAKE_CURRENT_BINARY_DIR}/model_grids_crs
                 ${CMAKE_CURRENT_SOURCE_DIR}/io/data/bay_epsg6372.geojson --size 400 -k 4)
set_tests_properties(ModelGrids.UgridWithACrsAgreesWithTheMsh PROPERTIES TIMEOUT 300)
# --output-crs EPSG:4326 (SCHISM's hgrid.ll, ADCIRC in lon/lat): every file in lon/lat, the
# nodes those of the native run transformed by GDAL's osr, depths sampled from lon/lat.
add_test(NAME ModelGrids.OutputCrsLonLatAgreesWithOsr
         COMMAND sh -c "mkdir -p model_grids_ll && ${PARAQUAD_PYTHON} ${PROJECT_SOURCE_DIR}/scripts/synthetic_depth.py ${CMAKE_CURRENT_SOURCE_DIR}/io/data/bay_epsg6372.geojson model_grids_ll/depth.tif --cell 100 --slope 0.01 --max 50 && ${PARAQUAD_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/model_grids.py $<TARGET_FILE:paraquad> model_grids_ll ${CMAKE_CURRENT_SOURCE_DIR}/io/data/bay_epsg6372.geojson --size 400 -k 4 --output-crs EPSG:4326 --depth model_grids_ll/depth.tif"
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(ModelGrids.OutputCrsLonLatAgreesWithOsr PROPERTIES TIMEOUT 300)
# --domain from land polygons (issue 22 item 7): the bundled Gulf turned into land around a
# box, cut by the box again, is the bundled water inside it (GEOS through python3-gdal's
# ogr: area, symmetric difference, the open segments on the box's sides).
add_test(NAME Domain.WaterFromLandIsTheBundledWaterInsideTheBox
         COMMAND ${PARAQUAD_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/domain_from_land.py
                 $<TARGET_FILE:paraquad> ${CMAKE_CURRENT_BINARY_DIR}/domain_from_land
                 ${PROJECT_SOURCE_DIR}/data/gulf_of_mexico.geojson.gz 3600000,1800000,4000000,2150000)
set_tests_properties(Domain.WaterFromLandIsTheBundledWaterInsideTheBox PROPERTIES TIMEOUT 600)
# Node depths from the demo's synthetic raster (scripts/synthetic_depth.py) on the pipe:
# every file's depths the same, and not all 0.
add_test(NAME ModelGrids.SyntheticDepthsAgreeInEveryFormat
         COMMAND sh -c "mkdir -p model_grids_depth && $<TARGET_FILE:paraquad> info builtin:pipe -o model_grids_depth/region.geojson > /dev/null && ${PARAQUAD_PYTHON} ${PROJECT_SOURCE_DIR}/scripts/synthetic_depth.py model_grids_depth/region.geojson model_grids_depth/depth.tif --cell 5 --slope 0.5 --max 100 && ${PARAQUAD_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/model_grids.py $<TARGET_FILE:paraquad> model_grids_depth builtin:pipe:800 -k 4 --cells 800 --depth model_grids_depth/depth.tif"
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(ModelGrids.SyntheticDepthsAgreeInEveryFormat PROPERTIES TIMEOUT 300)

# The Python module (issue 23): pytest (Debian's python3-pytest) on build/<preset>/python.
if(PARAQUAD_BUILD_PYTHON)
  add_test(NAME Python.Pytest
           COMMAND env PYTHONPATH=${PROJECT_BINARY_DIR}/python
                   PARAQUAD_BINARY=$<TARGET_FILE:paraquad>
                   PARAQUAD_TESTS_ROOT=${PROJECT_SOURCE_DIR}/tests
                   ${PARAQUAD_PYTHON} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(Python.Pytest PROPERTIES TIMEOUT 600)
endif()

# The installed CMake package (issue 23): install, then examples/mesh_plate built against it.
add_test(NAME Package.InstalledExampleBuildsAndRuns
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package/test_installed_example.sh
                 ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${PARAQUAD_PYTHON})
set_tests_properties(Package.InstalledExampleBuildsAndRuns PROPERTIES TIMEOUT 600)
if(PARAQUAD_BUILD_PYTHON)
  add_test(NAME Python.PipInstallInAVirtualEnvironment
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/python/test_pip_install.sh
                   ${PROJECT_SOURCE_DIR} ${PARAQUAD_PYTHON} ${PROJECT_BINARY_DIR})
  set_tests_properties(Python.PipInstallInAVirtualEnvironment PROPERTIES TIMEOUT 600)
endif()

# The API reference (make docs): Doxygen fails on any undocumented public name.
find_program(DOXYGEN_EXECUTABLE doxygen)
if(DOXYGEN_EXECUTABLE)
  add_test(NAME Docs.ApiReferenceHasEveryPublicNameDocumented
           COMMAND ${CMAKE_COMMAND} -E env PARAQUAD_DOCS_OUTPUT=${PROJECT_BINARY_DIR}/docs
                   ${DOXYGEN_EXECUTABLE} docs/Doxyfile
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endif()

# A development tool (tests/tools/dump_subregions.cpp: every part's rings as GeoJSON, to look
# at a partitioned mesh's bad corners with the parts over it); built with the tests so that
# it keeps compiling, and run once on a small job so that it keeps working.
add_executable(dump_subregions tools/dump_subregions.cpp)
target_link_libraries(dump_subregions PRIVATE paraquad_pipeline paraquad_io nlohmann_json::nlohmann_json)
add_test(NAME Tools.DumpSubregions
         COMMAND dump_subregions builtin:key:400 0 4 ${CMAKE_CURRENT_BINARY_DIR}/dump_subregions.geojson)
set_tests_properties(Tools.DumpSubregions PROPERTIES TIMEOUT 300
                     PASS_REGULAR_EXPRESSION "^4 parts, [0-9]+ nodes")
