# The board's build-time robot profile (docs/firmware.md): a robot profile YAML file read at configure time
# into a header of constants (core::GivenProfile), which the firmware completes and checks with its own
# functions. The cross build cannot run a host program, so the file is read here, in CMake.
#
# The field names, which are required and the schema version come from the firmware's table
# (firmware/core/include/diffbot/core/robot_profile.hpp, kProfileFieldTable, kRobotProfileSchema); the ranges
# are checked by the compiler against the same table (static_asserts in the generated header, each naming the
# file, the line and the key). Refused here in one FATAL_ERROR line naming the file, the line and the key, as
# the host's YAML reader refuses them: an unknown key, a key given twice, a value that is not a number, a
# missing required field, another schema.
#
# The accepted syntax is the block-style subset the shipped profiles use (docs/robot_profile.md):
#   schema: 1          # comments after '#'
#   name: my_robot
#   robot:
#     r: 0.0975        # one `key: number` line per field, indented the same
# A number is a decimal (optionally signed, with a fraction and an exponent), optionally quoted. The messages
# start with a blank: CMake prints such a line as it is, unwrapped.

get_filename_component(_table ${CMAKE_CURRENT_LIST_DIR}/../firmware/core/include/diffbot/core/robot_profile.hpp
                       ABSOLUTE)
set(DIFFBOT_PROFILE_TABLE_HEADER ${_table} CACHE INTERNAL "the robot profile's field table")

# Reads the table into the caller's scope: _diffbot_profile_names, _required, _schema, and the fields'
# ranges (text for the messages) as global properties.
function(_diffbot_read_profile_table)
  file(READ ${DIFFBOT_PROFILE_TABLE_HEADER} src)
  string(REGEX MATCH "kRobotProfileSchema = ([0-9]+);" _ "${src}")
  set(schema ${CMAKE_MATCH_1})
  string(REGEX MATCH "kProfileFieldTable = {{(.*)}};" _ "${src}")
  set(table "${CMAKE_MATCH_1}")
  # One entry: {"name", min, max, "unit", "what", required, sign}; an entry may wrap onto the next line.
  set(entry_re "{\"([A-Za-z_0-9]+)\",[ \n]*([^,]+),[ \n]*([^,]+),[ \n]*\"([^\"]*)\",[ \n]*\"([^\"]*)\",[ \n]*(true|false),[ \n]*(true|false)}")
  string(REGEX MATCHALL "${entry_re}" entries "${table}")
  set(names "")
  set(required "")
  set(i 0)
  foreach(e IN LISTS entries)
    string(REGEX MATCH "${entry_re}" _ "${e}")
    list(APPEND names ${CMAKE_MATCH_1})
    if(CMAKE_MATCH_6 STREQUAL "true")
      list(APPEND required ${CMAKE_MATCH_1})
    endif()
    if(CMAKE_MATCH_7 STREQUAL "true")
      set(range "-1 or 1")
    else()
      set(range "in [${CMAKE_MATCH_2}, ${CMAKE_MATCH_3}]")
      if(NOT CMAKE_MATCH_4 STREQUAL "")
        string(APPEND range " ${CMAKE_MATCH_4}")
      endif()
    endif()
    set_property(GLOBAL PROPERTY _diffbot_profile_range_${CMAKE_MATCH_1} "the ${CMAKE_MATCH_5} ${range}")
    set_property(GLOBAL PROPERTY _diffbot_profile_index_${CMAKE_MATCH_1} ${i})
    math(EXPR i "${i} + 1")
  endforeach()
  # kProfileFields: the enum's entries before kCount.
  string(REGEX MATCH "enum class ProfileField : std::uint8_t {([^}]*)}" _ "${src}")
  string(REGEX MATCHALL "k[A-Za-z0-9]+" enumerators "${CMAKE_MATCH_1}")
  list(REMOVE_ITEM enumerators kCount)
  list(LENGTH enumerators n_enum)
  list(LENGTH names n)
  if(schema STREQUAL "" OR NOT n EQUAL n_enum OR n EQUAL 0)
    message(FATAL_ERROR " ${DIFFBOT_PROFILE_TABLE_HEADER}: cannot read kProfileFieldTable (${n} entries, ${n_enum} "
                        "fields) or kRobotProfileSchema; cmake/DiffbotRobotProfile.cmake reads it")
  endif()
  set(_diffbot_profile_names "${names}" PARENT_SCOPE)
  set(_diffbot_profile_required "${required}" PARENT_SCOPE)
  set(_diffbot_profile_schema ${schema} PARENT_SCOPE)
endfunction()

# diffbot_robot_profile_header(<yaml file> <output header> <C++ namespace>)
#   Writes <output header> (rewritten only when its text changes) defining <namespace>::kProfile, a
#   core::GivenProfile, and <namespace>::kRobot<S>, the completed core::RobotProfile<S> (constexpr), and
#   reconfigures when the YAML file or the table changes.
function(diffbot_robot_profile_header yaml out namespace)
  _diffbot_read_profile_table()
  if(NOT EXISTS ${yaml} OR IS_DIRECTORY ${yaml})
    message(FATAL_ERROR " robot profile '${yaml}' not found")
  endif()
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${yaml} ${DIFFBOT_PROFILE_TABLE_HEADER})
  file(RELATIVE_PATH rel ${PROJECT_SOURCE_DIR} ${yaml})
  if(rel MATCHES "^\\.\\./")
    set(rel ${yaml})
  endif()
  get_filename_component(stem ${yaml} NAME_WE)
  set(name ${stem})

  file(READ ${yaml} content)
  # One list element per line: protect the characters CMake lists treat specially.
  string(REPLACE ";" "<semicolon>" content "${content}")
  string(REPLACE "[" "<lbracket>" content "${content}")
  string(REPLACE "]" "<rbracket>" content "${content}")
  string(REPLACE "\\" "<backslash>" content "${content}")
  string(REPLACE "\n" ";" lines "${content}")

  set(number_re "^[+-]?([0-9]+\\.?[0-9]*|\\.[0-9]+)([eE][+-]?[0-9]+)?$")
  set(line_no 0)
  set(section "")
  set(indent "")
  set(schema_line "")
  set(robot_line "")
  set(top_seen "")
  set(given_keys "")
  foreach(raw IN LISTS lines)
    math(EXPR line_no "${line_no} + 1")
    set(at "${rel}:${line_no}")
    string(REGEX REPLACE "\r$" "" line "${raw}")
    # A comment starts at '#' at the line's start or after a blank.
    string(REGEX REPLACE "(^|[ \t])#.*$" "" line "${line}")
    string(REGEX REPLACE "[ \t]+$" "" line "${line}")
    if(line STREQUAL "" OR line STREQUAL "---")
      continue()
    endif()
    if(line MATCHES "^(\t*)\t")
      message(FATAL_ERROR " ${at}: a tab in the indentation (YAML indents with spaces)")
    endif()
    if(NOT line MATCHES "^( *)([A-Za-z_][A-Za-z0-9_]*)[ ]*:([ ]+(.*))?$")
      message(FATAL_ERROR " ${at}: '${line}' is not a 'key: value' line (the board build reads the block-style "
                          "profiles of docs/robot_profile.md)")
    endif()
    set(lead "${CMAKE_MATCH_1}")
    set(key "${CMAKE_MATCH_2}")
    set(value "${CMAKE_MATCH_4}")
    # A quoted scalar is its text, as for the host's reader.
    if(value MATCHES "^'(.*)'$")
      set(value "${CMAKE_MATCH_1}")
    elseif(value MATCHES "^\"(.*)\"$")
      set(value "${CMAKE_MATCH_1}")
    endif()

    if(lead STREQUAL "")
      set(section "")
      list(FIND top_seen "${key}" seen)
      if(NOT seen EQUAL -1)
        get_property(first GLOBAL PROPERTY _diffbot_profile_line_${key})
        message(FATAL_ERROR " ${at}: key '${key}' given twice (first on line ${first}); each key may appear once")
      endif()
      list(APPEND top_seen ${key})
      set_property(GLOBAL PROPERTY _diffbot_profile_line_${key} ${line_no})
      if(key STREQUAL "schema")
        set(schema_line ${line_no})
        if(NOT value STREQUAL "${_diffbot_profile_schema}")
          message(FATAL_ERROR " ${at}: schema = '${value}': this firmware reads robot profiles of schema "
                              "${_diffbot_profile_schema}")
        endif()
      elseif(key STREQUAL "name")
        if(value STREQUAL "")
          message(FATAL_ERROR " ${at}: name must be a non-empty string")
        endif()
        set(name "${value}")
      elseif(key STREQUAL "robot")
        if(NOT value STREQUAL "")
          message(FATAL_ERROR " ${at}: robot must be a map of the robot's fields, one 'key: number' line each")
        endif()
        set(section robot)
        set(robot_line ${line_no})
        set(indent "")
      else()
        message(FATAL_ERROR " ${at}: unknown key '${key}' (a robot profile has schema, name and robot)")
      endif()
      continue()
    endif()

    if(NOT section STREQUAL "robot")
      message(FATAL_ERROR " ${at}: '${key}' is indented under a key that is not robot")
    endif()
    if(indent STREQUAL "")
      set(indent "${lead}")
    elseif(NOT lead STREQUAL indent)
      message(FATAL_ERROR " ${at}: robot.${key} is indented unlike the fields before it")
    endif()
    list(FIND _diffbot_profile_names "${key}" index)
    if(index EQUAL -1)
      message(FATAL_ERROR " ${at}: unknown key 'robot.${key}' (docs/robot_profile.md lists them)")
    endif()
    list(FIND given_keys "${key}" seen)
    if(NOT seen EQUAL -1)
      get_property(first GLOBAL PROPERTY _diffbot_profile_line_robot.${key})
      message(FATAL_ERROR " ${at}: key 'robot.${key}' given twice (first on line ${first}); each key may appear "
                          "once")
    endif()
    get_property(range GLOBAL PROPERTY _diffbot_profile_range_${key})
    if(NOT value MATCHES "${number_re}")
      message(FATAL_ERROR " ${at}: robot.${key} = '${value}' is not a number: ${range}")
    endif()
    list(APPEND given_keys ${key})
    set_property(GLOBAL PROPERTY _diffbot_profile_line_robot.${key} ${line_no})
    set(value_${index} "${value}")
    set(line_${index} ${line_no})
  endforeach()

  if(schema_line STREQUAL "")
    message(FATAL_ERROR " ${rel}: schema is missing: 'schema: ${_diffbot_profile_schema}' (the profile layout "
                        "this firmware reads)")
  endif()
  if(robot_line STREQUAL "")
    message(FATAL_ERROR " ${rel}: robot is missing: the map of the robot's fields")
  endif()
  foreach(key IN LISTS _diffbot_profile_required)
    list(FIND given_keys ${key} seen)
    if(seen EQUAL -1)
      get_property(range GLOBAL PROPERTY _diffbot_profile_range_${key})
      message(FATAL_ERROR " ${rel}:${robot_line}: robot.${key} is missing: ${range} (required)")
    endif()
  endforeach()
  # Clear the per-file line properties for the next file.
  foreach(key IN LISTS top_seen)
    set_property(GLOBAL PROPERTY _diffbot_profile_line_${key})
  endforeach()
  foreach(key IN LISTS given_keys)
    set_property(GLOBAL PROPERTY _diffbot_profile_line_robot.${key})
  endforeach()

  # The header: the values as C++ literals (the compiler reads them as strtod does), the given bits, and a
  # static_assert per given field against the firmware's table.
  string(REPLACE "\"" "\\\"" name_text "${name}")
  set(values "")
  set(checks "")
  set(derived "")
  set(given 0)
  list(LENGTH _diffbot_profile_names n)
  math(EXPR last "${n} - 1")
  foreach(i RANGE ${last})
    list(GET _diffbot_profile_names ${i} key)
    if(DEFINED value_${i})
      set(v "${value_${i}}")
      if(NOT v MATCHES "[.eE]")
        string(APPEND v ".0")
      endif()
      string(APPEND values "        ${v},  // ${key}, line ${line_${i}}\n")
      math(EXPR given "${given} | (1 << ${i})")
      string(APPEND checks "static_assert(core::in_range(static_cast<core::ProfileField>(${i}), kProfile.value[${i}]),\n"
                           "              \"${rel}:${line_${i}}: robot.${key} = ${value_${i}} is out of range \"\n"
                           "              \"(core::kProfileFieldTable, docs/robot_profile.md)\");\n")
    else()
      string(APPEND values "        0.0,  // ${key}, not given\n")
      string(APPEND derived "static_assert(core::in_range(static_cast<core::ProfileField>(${i}), core::profile_value(kRobot<double>, static_cast<core::ProfileField>(${i}))) &&\n"
                            "                  core::in_range(static_cast<core::ProfileField>(${i}), core::profile_value(kRobot<float>, static_cast<core::ProfileField>(${i}))),\n"
                            "              \"${rel}: robot.${key} derived from the given fields is out of range \"\n"
                            "              \"(core::kProfileFieldTable): give it in the profile\");\n")
    endif()
  endforeach()
  math(EXPR given_hex "${given}" OUTPUT_FORMAT HEXADECIMAL)
  string(CONCAT text "// Generated by cmake/DiffbotRobotProfile.cmake from ${rel}: edit that file, not this one.\n"
           "#pragma once\n\n#include \"diffbot/core/robot_profile.hpp\"\n\nnamespace ${namespace} {\n\nnamespace core = ::diffbot::core;\n\n"
           "inline constexpr core::GivenProfile kProfile{\n    \"${name_text}\",\n    \"${rel}\",\n    {{\n"
           "${values}    }},\n    ${given_hex}u};\n\n"
           "static_assert(core::missing_required_field(kProfile.given) == core::ProfileField::kCount,\n"
           "              \"${rel}: a required field is missing\");\n"
           "${checks}\n"
           "/// The whole profile, completed at compile time by the firmware's own function (geometry_defaults(),\n"
           "/// the given fields, derive_limits()): what the host's YAML reader gives for the same file.\n"
           "template <typename S>\ninline constexpr core::RobotProfile<S> kRobot = core::complete_profile<S>(kProfile);\n\n"
           "${derived}"
           "static_assert(core::inertia_entries(kRobot<double>.params).m11 * core::inertia_entries(kRobot<double>.params).m11 -\n"
           "                      core::inertia_entries(kRobot<double>.params).m12 * core::inertia_entries(kRobot<double>.params).m12 >\n"
           "                  0.0,\n"
           "              \"${rel}: robot mc, mw, Ic, Iw, Im, d, r and R give an inertia matrix M of model (1) that is \"\n"
           "              \"not positive definite\");\n"
           "\n}  // namespace ${namespace}\n")
  string(REPLACE "<semicolon>" ";" text "${text}")
  string(REPLACE "<lbracket>" "[" text "${text}")
  string(REPLACE "<rbracket>" "]" text "${text}")
  string(REPLACE "<backslash>" "\\\\" text "${text}")
  file(WRITE ${out}.tmp "${text}")
  configure_file(${out}.tmp ${out} COPYONLY)
  file(REMOVE ${out}.tmp)
endfunction()
