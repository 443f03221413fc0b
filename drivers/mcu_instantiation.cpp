// Compiles both polled drivers against the board's CMSDK UART on the firmware target (no
// exceptions, no RTTI, no heap), so a driver that would not build for the MCU fails here first.
#include "mcu/cmsdk_uart.hpp"
#include "st16rt/st16rt_driver.hpp"
#include "tufftilt/d801_driver.hpp"

template class dss::st16rt::St16Driver<dss::mcu::CmsdkUart>;
template class dss::tufftilt::D801Driver<dss::mcu::CmsdkUart>;
