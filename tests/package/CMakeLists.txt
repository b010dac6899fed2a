# The installed package used from outside the tree (docs/install.md): a fresh install of the
# firmware component, a CMake project and a pkg-config user of it, no path of the tree in it.
# The release build only (the sanitizer build's library needs the sanitizer runtime).
if(NOT AIRTUBE_SANITIZE)
  add_test(NAME package:firmware_consumer
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package_test.sh ${PROJECT_SOURCE_DIR}
                   ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work)
  # The Debian packages (packaging/): built, lintian-clean of errors, unpacked and flown.
  add_test(NAME package:deb
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/deb_test.sh ${PROJECT_SOURCE_DIR}
                   ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/deb-work)
endif()
