# Compile rules every firmware/ target follows (docs/design.md §7): portable C++17,
# single precision, no exceptions, no RTTI, Eigen without malloc, warnings are errors.
function(fleet_firmware_options target)
    target_compile_features(${target} PUBLIC cxx_std_17)
    target_compile_options(${target} PRIVATE
        -Wall -Wextra -Wconversion -Wsign-conversion -Wdouble-promotion -Wshadow -Werror
        $<$<COMPILE_LANGUAGE:CXX>:-fno-exceptions -fno-rtti>)
    # Public: the header-only solvers are instantiated in whatever translation unit includes
    # them (tests, benchmarks, the host simulator), and there too a square root must be the
    # instruction, not a library call that may set errno (which also keeps the QP's row loops
    # from vectorising). Results are the same either way; only errno is never written.
    target_compile_options(${target} PUBLIC -fno-math-errno)
    # Public: any translation unit that includes firmware headers must not let Eigen allocate.
    target_compile_definitions(${target} PUBLIC EIGEN_NO_MALLOC)
endfunction()
