# hairvk_version.h, in HAIRVK_VERSION_INCLUDE_DIR: kHairvkVersion (project()'s
# VERSION) and kHairvkGitCommit, the commit of the checkout configured, or
# "unknown" where the sources are not a git checkout of their own (a copy, a
# tarball). Read when cmake configures: re-run cmake after a commit to update it.
set(HAIRVK_GIT_COMMIT unknown)
find_package(Git QUIET)
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} -C ${PROJECT_SOURCE_DIR} rev-parse --show-toplevel
                  OUTPUT_VARIABLE hairvk_git_top OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE hairvk_git_status
                  ERROR_QUIET)
  # Only the sources' own repository: not one that holds a copy of them.
  file(REAL_PATH "${PROJECT_SOURCE_DIR}" hairvk_source_dir)
  if(hairvk_git_status EQUAL 0 AND hairvk_git_top)
    file(REAL_PATH "${hairvk_git_top}" hairvk_git_top)
  endif()
  if(hairvk_git_status EQUAL 0 AND hairvk_git_top STREQUAL hairvk_source_dir)
    execute_process(COMMAND ${GIT_EXECUTABLE} -C ${PROJECT_SOURCE_DIR} rev-parse --short=12 HEAD
                    OUTPUT_VARIABLE hairvk_git_commit OUTPUT_STRIP_TRAILING_WHITESPACE
                    RESULT_VARIABLE hairvk_git_status ERROR_QUIET)
    if(hairvk_git_status EQUAL 0 AND hairvk_git_commit)
      set(HAIRVK_GIT_COMMIT ${hairvk_git_commit})
    endif()
  endif()
endif()
set(HAIRVK_VERSION_INCLUDE_DIR ${PROJECT_BINARY_DIR}/generated)
configure_file(${CMAKE_CURRENT_LIST_DIR}/hairvk_version.h.in ${HAIRVK_VERSION_INCLUDE_DIR}/hairvk_version.h @ONLY)
message(STATUS "hairvk: version ${PROJECT_VERSION}, git commit ${HAIRVK_GIT_COMMIT}")
