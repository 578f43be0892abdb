# The C++ codecs generated from the DBC (tools/dbc/generate_codecs.py, canmatrix): one rule for
# the main build (can_dbc/) and the standalone fuzz build (tests/fuzz/).
#   fleet_generate_codecs(<target> <repository root> <python> <dbc> <output dir>)
# writes <output dir>/fleet_can/codecs.hpp, catalogue.hpp, secoc_plan.hpp and routes.hpp; <target> builds them.
function(fleet_generate_codecs target root python dbc out_dir)
    set(headers ${out_dir}/fleet_can/codecs.hpp ${out_dir}/fleet_can/catalogue.hpp ${out_dir}/fleet_can/secoc_plan.hpp
                ${out_dir}/fleet_can/routes.hpp)
    add_custom_command(
        OUTPUT ${headers}
        COMMAND ${python} ${root}/tools/dbc/generate_codecs.py ${dbc} ${out_dir}
        DEPENDS ${dbc} ${root}/tools/dbc/generate_codecs.py
        COMMENT "Generating CAN codecs from can_dbc/fleet.dbc"
        VERBATIM)
    add_custom_target(${target} DEPENDS ${headers})
endfunction()
