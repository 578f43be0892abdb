# Compile rules every firmware/ target follows (docs/design.md §7): portable C++17,
# single precision, no exceptions, no RTTI, Eigen without malloc, warnings are errors.
function(fleet_firmware_options target)
    target_compile_features(${target} PUBLIC cxx_std_17)
    target_compile_options(${target} PRIVATE
        -Wall -Wextra -Wconversion -Wsign-conversion -Wdouble-promotion -Wshadow -Werror -fno-math-errno
        $<$<COMPILE_LANGUAGE:CXX>:-fno-exceptions -fno-rtti>)
    # Public: any translation unit that includes firmware headers must not let Eigen allocate.
    target_compile_definitions(${target} PUBLIC EIGEN_NO_MALLOC)
endfunction()
