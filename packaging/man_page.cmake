# cmake -DPROGRAM=PATH -DPAGE=OUT.1.gz -DHELP2MAN=.. -DGZIP=.. -DINCLUDE=common.h2m
#       -DDATA_DIR=PREFIX/share/airtube -P man_page.cmake
# One program's man page from its --help and --version (help2man), compressed for Debian.
# The program runs by its name on PATH, so the page's usage line says "airtube-fly", not the
# build tree's path; AIRTUBE_DATA_DIR points at the installed data, so the defaults it prints
# name the installed routes, not the build tree's.
get_filename_component(name ${PROGRAM} NAME)
get_filename_component(folder ${PROGRAM} DIRECTORY)
execute_process(COMMAND ${PROGRAM} --help OUTPUT_VARIABLE help RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${name} --help failed (${rc})")
endif()
# The NAME section: the description's first sentence ("airtube-fly: flies a route ... folder.").
if(NOT help MATCHES "^${name}: ([^\n]*)")
  message(FATAL_ERROR "${name} --help does not start with '${name}: '")
endif()
set(description "${CMAKE_MATCH_1}")
string(REGEX REPLACE "\\. .*" "" description "${description}")
string(REGEX REPLACE "\\.$" "" description "${description}")
get_filename_component(page_dir ${PAGE} DIRECTORY)
file(MAKE_DIRECTORY ${page_dir})
string(REGEX REPLACE "\\.gz$" "" plain ${PAGE})
set(ENV{PATH} "${folder}:$ENV{PATH}")
set(ENV{AIRTUBE_DATA_DIR} ${DATA_DIR})
execute_process(
  COMMAND ${HELP2MAN} --no-info --section=1 --name=${description} --include=${INCLUDE}
          --output=${plain} ${name}
  RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "help2man ${name} failed: ${err}")
endif()
execute_process(COMMAND ${GZIP} -9nf ${plain} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "gzip ${plain} failed")
endif()
