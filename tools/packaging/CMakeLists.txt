# Installing and packaging: `cmake --install build --prefix P` lays out P/bin, P/share/kumite/data
# (found by the programs from their own location), docs, man pages, the desktop entry, icon,
# AppStream metainfo and bash completion; `cpack` (run in the build folder) makes the .deb.
# Programs added later install themselves with: install(TARGETS NAME RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# and get a man page with: kumite_man_page(NAME "one-line description").

install(TARGETS kumite kumite-bench kumite-netcond RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/kumite/data)
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})

install(FILES org.kumite.Kumite.desktop DESTINATION ${CMAKE_INSTALL_DATADIR}/applications)
install(FILES kumite.svg DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/scalable/apps)
configure_file(org.kumite.Kumite.metainfo.xml ${CMAKE_CURRENT_BINARY_DIR}/org.kumite.Kumite.metainfo.xml @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/org.kumite.Kumite.metainfo.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/metainfo)
install(FILES kumite.bash-completion DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions RENAME kumite)
# bash-completion loads completions by command name: the other programs share kumite's file.
foreach(program kumite-bench kumite-netcond)
  install(CODE "file(CREATE_LINK kumite \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_DATADIR}/bash-completion/completions/${program}\" SYMBOLIC)")
endforeach()

# Man pages from each program's --help and --version (help2man), compressed as Debian wants.
find_program(HELP2MAN help2man)
find_program(GZIP gzip)
option(KUMITE_MAN_PAGES "Make man pages with help2man" ON)
function(kumite_man_page program description)
  if(NOT KUMITE_MAN_PAGES OR NOT HELP2MAN OR NOT GZIP)
    return()
  endif()
  set(page ${CMAKE_CURRENT_BINARY_DIR}/${program}.1)
  add_custom_command(
    OUTPUT ${page}.gz
    COMMAND ${HELP2MAN} --no-info --no-discard-stderr --section 1 --name ${description} --output ${page} $<TARGET_FILE:${program}>
    COMMAND ${GZIP} -9nf ${page}
    DEPENDS ${program}
    COMMENT "help2man: ${program}.1"
    VERBATIM)
  add_custom_target(man-${program} ALL DEPENDS ${page}.gz)
  install(FILES ${page}.gz DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
endfunction()
if(KUMITE_MAN_PAGES AND NOT HELP2MAN)
  message(STATUS "help2man not found: no man pages (install help2man, or -DKUMITE_MAN_PAGES=OFF to silence this)")
endif()
kumite_man_page(kumite "two-player martial-arts game with intelligent middle-level control")
kumite_man_page(kumite-bench "benchmarks of Kumite's physics, optimizer, planner and AI")
kumite_man_page(kumite-netcond "seeded UDP network conditioner for testing network play")

# The .deb: `cpack -G DEB` in the build folder. Depends: comes from the shared libraries the
# programs link (dpkg-shlibdeps), plus what is used at run time without linking.
set(CPACK_PACKAGE_NAME kumite)
set(CPACK_PACKAGE_VENDOR "Kumite developers")
set(CPACK_PACKAGE_CONTACT "Kumite developers <kumite@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "two-player martial-arts game with intelligent middle-level control")
set(CPACK_PACKAGE_DESCRIPTION "Click the opponent's head or chest to punch it, or drag your own hand to block:
an online optimizer finds the joint motions that do it, every frame, on a physically simulated
upper-body fighter. Play against the AI or over the internet (deterministic lockstep).")
set(CPACK_GENERATOR DEB)
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION games)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "fontconfig")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "fonts-dejavu-core, xdg-user-dirs")
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "redis-server")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
include(CPack)
