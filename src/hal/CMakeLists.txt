# rteb::hal: Ackermann drive and RTK-GPS interfaces, simulated devices. (Still to come.)
rteb_add_component(NAME hal PUBLIC_DEPS rteb::core)
