add_library(phenorig_util STATIC util/result.cpp util/toml_reader.cpp util/atomic_file.cpp util/subprocess.cpp util/clock.cpp)
target_include_directories(phenorig_util PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(phenorig_util PUBLIC tl::expected PRIVATE tomlplusplus::tomlplusplus phenorig_common)

add_library(phenorig_plc STATIC plc/endpoint.cpp plc/register_profile.cpp plc/turntable_client.cpp)
target_link_libraries(phenorig_plc PUBLIC phenorig_util phenorig_common PkgConfig::MODBUS)

add_library(phenorig_rig STATIC rig/rig_file.cpp rig/camera_geometry.cpp)
target_link_libraries(phenorig_rig PUBLIC phenorig_plc phenorig_util Eigen3::Eigen)



# The trait engine: depends on no rig code (a user can take it alone).
add_library(phenorig_traits STATIC traits/cloud.cpp traits/io/cloud_io.cpp traits/io/ply_header.cpp traits/io/ply_reader.cpp traits/io/pcd_reader.cpp traits/io/mapped_file.cpp traits/io/text_cloud.cpp traits/io/las_reader.cpp traits/io/las_writer.cpp
  traits/measure/canopy_1d.cpp traits/measure/voxel_traits.cpp traits/measure/canopy_parameters.cpp
  traits/measure/cgal_hulls.cpp traits/measure/cgal_alpha_shapes.cpp traits/measure/cgal_obb.cpp
  traits/filter/voxel_grid.cpp traits/filter/kdtree.cpp traits/filter/morton.cpp traits/filter/outliers.cpp
  traits/segment/clustering.cpp traits/filter/colour.cpp traits/filter/transform.cpp traits/filter/level.cpp
  traits/filter/reference_scale.cpp traits/filter/crop.cpp traits/measure/platform_traits.cpp
  traits/stats/validation.cpp traits/measure/presets.cpp traits/measure/trait_uncertainty.cpp traits/field/roughness.cpp traits/field/cloth_ground.cpp traits/field/plot_traits.cpp traits/field/regularise.cpp traits/field/plant_instances.cpp traits/field/growth_grid.cpp traits/field/leaf_attachment.cpp traits/field/instance_evaluation.cpp traits/field/instance_traits.cpp traits/field/instance_baselines.cpp traits/segment/hdbscan.cpp
  traits/organs/plant_graph.cpp traits/organs/level_set_tree.cpp traits/organs/organ_segmentation.cpp
  traits/organs/octree_baseline.cpp traits/organs/leaflets.cpp traits/organs/leaf_geometry.cpp traits/organs/poisson_leaf_mesh.cpp traits/organs/organ_traits.cpp traits/organs/organ_evaluation.cpp traits/organs/labelled_truth.cpp traits/organs/segmentation_from_labels.cpp)
target_include_directories(phenorig_traits PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PCL_INCLUDE_DIRS})
find_package(Threads REQUIRED)
target_link_libraries(phenorig_traits PUBLIC phenorig_util Eigen3::Eigen Threads::Threads
  PRIVATE ${PCL_COMMON_LIBRARIES} ${PCL_SAMPLE_CONSENSUS_LIBRARIES} ${PCL_SURFACE_LIBRARIES} CGAL::CGAL qhull_r)


# Field plot maps (GDAL/OGR): above the trait engine, which stays free of GDAL.
add_library(phenorig_geo STATIC geo/plot_map.cpp geo/plot_geojson.cpp)
target_include_directories(phenorig_geo PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(phenorig_geo PUBLIC phenorig_util Eigen3::Eigen nlohmann_json::nlohmann_json PRIVATE GDAL::GDAL)

# Cameras: the Aravis driver (GigE Vision, USB3 Vision) and the simulated GigE camera.
add_library(phenorig_camera STATIC camera/aravis/aravis_camera.cpp camera/aravis/pixel_convert.cpp
  camera/sim/sim_gige_camera.cpp camera/v4l2/v4l2_camera.cpp camera/libcamera/libcamera_camera.cpp camera/open_camera.cpp)
target_include_directories(phenorig_camera PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(phenorig_camera PUBLIC phenorig_util PkgConfig::ARAVIS PRIVATE PkgConfig::LIBCAMERA opencv_imgproc
  opencv_imgcodecs)

# Schedules: weekly and one-off slots (below the store, which keeps them).
add_library(phenorig_sched STATIC sched/schedule.cpp)
target_include_directories(phenorig_sched PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(phenorig_sched PUBLIC phenorig_util)

# The store: scan folders (and, with the daemon, the SQLite database).
add_library(phenorig_store STATIC store/scan_folder.cpp store/plant_fields.cpp store/database.cpp)
target_link_libraries(phenorig_store PUBLIC phenorig_rig phenorig_sched phenorig_util nlohmann_json::nlohmann_json PRIVATE SQLiteCpp)

# Acquisition: a turn of the table with the camera on its trigger line, frames paired with pulses,
# written into a scan folder.
add_library(phenorig_acquire STATIC acquire/frame_png.cpp acquire/frame_pairing.cpp acquire/turn_acquisition.cpp acquire/scan_writer.cpp acquire/scan_sequence.cpp
  acquire/rig_devices.cpp)
target_link_libraries(phenorig_acquire PUBLIC phenorig_camera phenorig_plc phenorig_rig phenorig_store
  PRIVATE opencv_imgcodecs opencv_imgproc)

# Reconstruction: a scan folder to a metric plant cloud.
add_library(phenorig_recon STATIC recon/silhouette.cpp recon/space_carving.cpp recon/voxel_surface.cpp recon/photo_consistency.cpp recon/patch_agreement.cpp recon/surface_refine.cpp recon/recon_options.cpp recon/self_check.cpp recon/recon_pipeline.cpp
  recon/colmap_cli.cpp recon/colmap_runner.cpp recon/colmap_sfm.cpp recon/colmap_dense.cpp recon/calibration.cpp)
target_link_libraries(phenorig_recon PUBLIC phenorig_traits phenorig_rig phenorig_store opencv_core
  PRIVATE opencv_imgproc opencv_imgcodecs opencv_calib3d SQLite::SQLite3)

# Analysis across scans: regression models (Boost.Math for the distributions).
add_library(phenorig_analysis STATIC analysis/data_table.cpp analysis/linear_model.cpp analysis/stepwise.cpp analysis/curve_forms.cpp
  analysis/growth_curve.cpp analysis/calendar.cpp analysis/growth_report.cpp analysis/thermal_time.cpp
  analysis/climate_log.cpp analysis/phyllochron.cpp analysis/repeatability.cpp
  analysis/model_report.cpp)
target_include_directories(phenorig_analysis PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(phenorig_analysis PUBLIC phenorig_util Eigen3::Eigen nlohmann_json::nlohmann_json)

# Jobs: what a job is and where it runs (a local child process, or Slurm).
add_library(phenorig_jobs STATIC jobs/job_spec.cpp jobs/local_runner.cpp jobs/slurm_runner.cpp)
target_link_libraries(phenorig_jobs PUBLIC phenorig_util nlohmann_json::nlohmann_json)

# phenorig (the trait engine, the turntable, the daemon client) and phenorig-imaging (the image
# commands, which phenorig execs): apart, so that a trait command does not pay for loading the
# image libraries (app/imaging_commands.hpp).
# Every program links jemalloc with its configuration (an object, so the linker keeps it).
add_library(phenorig_allocator OBJECT util/jemalloc_config.cpp)
target_link_libraries(phenorig_allocator PUBLIC PkgConfig::JEMALLOC)

add_executable(phenorig app/phenorig_main.cpp app/turntable_command.cpp app/traits_command.cpp app/bootstrap_options.cpp app/cloud_commands.cpp app/field_commands.cpp app/plots_command.cpp app/plot_measure.cpp app/plots_by_plot.cpp app/plants_in_plot_command.cpp app/json_csv.cpp
  app/client_commands.cpp app/job_command.cpp app/organs_command.cpp app/organs_report.cpp app/organ_bootstrap.cpp app/model_command.cpp app/growth_command.cpp
  app/climate_commands.cpp app/daemon_client.cpp app/rig_command.cpp)
target_link_libraries(phenorig PRIVATE phenorig_allocator phenorig_rig phenorig_plc phenorig_traits phenorig_geo phenorig_analysis phenorig_jobs PkgConfig::HTTPLIB CLI11::CLI11
  nlohmann_json::nlohmann_json)
add_executable(phenorig-imaging app/phenorig_imaging_main.cpp app/camera_command.cpp app/acquire_command.cpp
  app/recon_command.cpp app/calibrate_command.cpp)
target_link_libraries(phenorig-imaging PRIVATE phenorig_allocator phenorig_rig phenorig_camera phenorig_acquire phenorig_recon opencv_imgcodecs
  opencv_imgproc CLI11::CLI11 nlohmann_json::nlohmann_json)
add_dependencies(phenorig phenorig-imaging)

# phenorigd: the daemon.
add_library(phenorig_daemon STATIC app/daemon/rig_service.cpp app/daemon/scan_service.cpp app/daemon/job_service.cpp app/daemon/schedule_service.cpp app/daemon/http_api.cpp app/daemon/http_util.cpp app/daemon/routes_plants.cpp app/daemon/routes_scans.cpp app/daemon/routes_jobs.cpp app/daemon/routes_analysis.cpp app/daemon/routes_rig.cpp app/daemon/routes_views.cpp app/daemon/rig_control.cpp app/daemon/climate_service.cpp app/daemon/drift.cpp app/daemon/guarded_server.cpp app/daemon/recon_job.cpp app/daemon/stored_uncertainty.cpp app/daemon/barcode_reader.cpp
            app/daemon/barcode_decoder.cpp)
target_include_directories(phenorig_daemon PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/app)
target_compile_definitions(phenorig_daemon PRIVATE PHENORIG_VERSION="${PROJECT_VERSION}")  # a measurement's provenance
target_link_libraries(phenorig_daemon PUBLIC phenorig_acquire phenorig_recon phenorig_store phenorig_traits phenorig_analysis phenorig_jobs
  nlohmann_json::nlohmann_json Threads::Threads PkgConfig::HTTPLIB PRIVATE opencv_imgproc opencv_imgcodecs)
add_executable(phenorigd app/phenorigd_main.cpp)
target_link_libraries(phenorigd PRIVATE phenorig_allocator phenorig_daemon CLI11::CLI11 PkgConfig::SYSTEMD)

# The layering, enforced as part of the build: a library's sources may include only their own
# folder and the folders of the libraries it links (directly or through them), checked again
# whenever one of its sources changes. The folder of each library:
set_target_properties(phenorig_util phenorig_allocator PROPERTIES PHENORIG_FOLDER util)
foreach(name plc rig traits camera sched store acquire recon analysis jobs)
  set_target_properties(phenorig_${name} PROPERTIES PHENORIG_FOLDER ${name})
endforeach()
set_target_properties(phenorig_daemon PROPERTIES PHENORIG_FOLDER app/daemon)
function(phenorig_enforce_layering target)
  get_target_property(folder ${target} PHENORIG_FOLDER)
  set(allowed "")
  set(queue ${target})
  set(seen "")
  while(queue)
    list(POP_FRONT queue t)
    if(t IN_LIST seen)
      continue()
    endif()
    list(APPEND seen ${t})
    get_target_property(links ${t} LINK_LIBRARIES)
    foreach(link IN LISTS links)
      string(REGEX REPLACE "^\\$<LINK_ONLY:(.*)>$" "\\1" link "${link}")
      if(link MATCHES "^phenorig_" AND TARGET ${link})
        get_target_property(linked_folder ${link} PHENORIG_FOLDER)
        if(linked_folder)
          get_filename_component(top ${linked_folder} NAME)
          list(APPEND allowed ${top})
          list(APPEND queue ${link})
        endif()
      endif()
    endforeach()
  endwhile()
  get_filename_component(own ${folder} NAME)
  list(APPEND allowed ${own})
  list(REMOVE_DUPLICATES allowed)
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.hpp)
  set(stamp ${CMAKE_CURRENT_BINARY_DIR}/layering/${target}.stamp)
  set(script ${CMAKE_CURRENT_SOURCE_DIR}/cmake/check_layering.cmake)
  add_custom_command(OUTPUT ${stamp}
    COMMAND ${CMAKE_COMMAND} -DFOLDER=${CMAKE_CURRENT_SOURCE_DIR}/${folder} "-DALLOWED=${allowed}" -DSTAMP=${stamp} -P ${script}
    DEPENDS ${sources} ${script} COMMENT "Checking the layering of host/${folder}" VERBATIM)
  add_custom_target(${target}_layering DEPENDS ${stamp})
  add_dependencies(${target} ${target}_layering)
endfunction()
foreach(target phenorig_util phenorig_plc phenorig_rig phenorig_traits phenorig_camera phenorig_sched phenorig_store
               phenorig_acquire phenorig_recon phenorig_analysis phenorig_jobs phenorig_daemon)
  phenorig_enforce_layering(${target})
endforeach()
