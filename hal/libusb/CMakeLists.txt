# USB-serial bridges claimed directly (Debian libusb-1.0-0-dev). The bridge protocol layer is
# separate from the libusb transfer layer so that tests can run it on a fake transport.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBUSB REQUIRED IMPORTED_TARGET libusb-1.0)
add_library(dss_hal_libusb STATIC usb_bridge.cpp usb_serial_port.cpp)
target_link_libraries(dss_hal_libusb PUBLIC dss_hal PRIVATE PkgConfig::LIBUSB dss_warnings)
