# airtube_install_programs(TARGET...): installs host programs into bin/ (component `programs`)
# and lists them in the global property AIRTUBE_INSTALLED_PROGRAMS, from which packaging/
# writes a man page for each: one list of what is installed, wherever the targets are defined.
function(airtube_install_programs)
  install(TARGETS ${ARGN} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT programs)
  set_property(GLOBAL APPEND PROPERTY AIRTUBE_INSTALLED_PROGRAMS ${ARGN})
endfunction()
