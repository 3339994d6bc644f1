rteb_add_test(NAME rteb_hal_tests
  SOURCES nmea_test.cpp nmea_stream_reader_test.cpp geodesy_test.cpp rtk_gps_localizer_test.cpp
          simulated_drive_test.cpp simulated_gnss_receiver_test.cpp
  DEPS rteb::hal)
