# warnings for project code (not for generated protobuf code, which gets its own target)
function(dcada_set_warnings target)
  target_compile_options(${target} INTERFACE
    $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wsign-conversion
      -Wnon-virtual-dtor -Wold-style-cast -Woverloaded-virtual>
    $<$<COMPILE_LANGUAGE:C>:-Wall -Wextra>)
  if(DCADA_WERROR)
    target_compile_options(${target} INTERFACE -Werror)
  endif()
endfunction()
