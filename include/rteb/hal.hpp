#pragma once

/// rteb::hal: Ackermann drive interface, NMEA 0183, WGS-84 geodesy, RTK-GPS localiser,
/// simulated devices.
#include "rteb/hal/ackermann_drive.hpp"
#include "rteb/hal/geodesy.hpp"
#include "rteb/hal/nmea.hpp"
#include "rteb/hal/nmea_stream_reader.hpp"
#include "rteb/hal/rtk_gps_localizer.hpp"
#include "rteb/hal/simulated_drive.hpp"
#include "rteb/hal/simulated_gnss_receiver.hpp"
