# Installing like a desktop program: the executables, the viewer's .desktop entry (opening Ping Viewer
# logs and session folders), its MIME type and icon; `cpack -G DEB` builds a .deb whose dependencies
# dpkg-shlibdeps reads off the installed binaries (Debian 12's package names, exact versions).
include(GNUInstallDirs)
install(TARGETS pipescan pipescan-view pipescan-live pipescan-emulator RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES pipescan-view.desktop DESTINATION ${CMAKE_INSTALL_DATADIR}/applications)
install(FILES pipescan-mime.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/mime/packages RENAME pipescan.xml)
install(FILES pipescan-view.svg DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/scalable/apps)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/datasets/worlds DESTINATION ${CMAKE_INSTALL_DATADIR}/pipescan)

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME pipescan)
set(CPACK_PACKAGE_VENDOR "pipescan")
set(CPACK_PACKAGE_CONTACT "pipescan maintainers <pipescan@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "In-pipe inspection from a Ping360 scanning sonar and a Ping1D echosounder")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# Not linked, but used at run time: Qt's platform plugins (xcb, offscreen) and a font.
set(CPACK_DEBIAN_PACKAGE_DEPENDS "qt6-qpa-plugins, fonts-dejavu-core")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
include(CPack)
