!> granular: a Fortran 2008 module over the libgranular C ABI (include/granular.h).
!>
!> Handles are derived types holding the C pointer (type(gr_scene_t),
!> type(gr_simulation_t)); release them explicitly with gr_scene_destroy and
!> gr_simulation_destroy. Every other public procedure is a function returning the
!> integer(c_int32_t) status of the C call (GR_OK = 0), and takes an optional
!> deferred-length `message` that receives the library's message (empty on GR_OK).
!> Positions and velocities are real(c_double) arrays x(2, n); disk indices are
!> 1-based here (0 = no disk), unlike the C ABI's 0-based ones. The bind(c)
!> interfaces are private.
!>
!> Build: gfortran -std=f2008 -c bindings/fortran/granular.f90, then link with
!>   gfortran host.f90 granular.o $(pkg-config --libs granular)
module granular
  use, intrinsic :: iso_c_binding, only: c_ptr, c_null_ptr, c_associated, c_int8_t, &
       c_int32_t, c_int64_t, c_size_t, c_double, c_char, c_null_char, c_f_pointer, c_loc
  implicit none
  private

  ! ---- constants (the values of include/granular.h; checked by tests/abi_hosts.rs)
  integer(c_int32_t), parameter, public :: GR_OK = 0
  integer(c_int32_t), parameter, public :: GR_COLLAPSE = 1
  integer(c_int32_t), parameter, public :: GR_BUDGET_EXHAUSTED = 2
  integer(c_int32_t), parameter, public :: GR_NO_COLLISIONS = 3
  integer(c_int32_t), parameter, public :: GR_STALLED = 4
  integer(c_int32_t), parameter, public :: GR_DIVERGED = 5
  integer(c_int32_t), parameter, public :: GR_ERROR_BASE = 100
  integer(c_int32_t), parameter, public :: GR_ERR_NULL_POINTER = 100
  integer(c_int32_t), parameter, public :: GR_ERR_INVALID_ARGUMENT = 101
  integer(c_int32_t), parameter, public :: GR_ERR_OVERLAP = 102
  integer(c_int32_t), parameter, public :: GR_ERR_BUFFER_TOO_SMALL = 103
  integer(c_int32_t), parameter, public :: GR_ERR_CHECKPOINT_CORRUPT = 104
  integer(c_int32_t), parameter, public :: GR_ERR_CHECKPOINT_TRUNCATED = 105
  integer(c_int32_t), parameter, public :: GR_ERR_CHECKPOINT_VERSION = 106
  integer(c_int32_t), parameter, public :: GR_ERR_ABI_MISMATCH = 107
  integer(c_int32_t), parameter, public :: GR_ERR_INTERNAL = 108
  integer(c_int32_t), parameter, public :: GR_ERR_TRACE_CORRUPT = 109
  integer(c_int32_t), parameter, public :: GR_ERR_TRACE_TRUNCATED = 110
  integer(c_int32_t), parameter, public :: GR_ERR_TRACE_VERSION = 111
  integer(c_int32_t), parameter, public :: GR_ERR_IO = 112
  integer(c_int32_t), parameter, public :: GR_ERR_BUSY = 113
  integer(c_int32_t), parameter, public :: GR_ERR_OUT_OF_MEMORY = 114
  integer(c_int32_t), parameter, public :: GR_LAW_ELASTIC = 0
  integer(c_int32_t), parameter, public :: GR_LAW_CONTACT_VELOCITY = 1
  integer(c_int32_t), parameter, public :: GR_LAW_MOMENTUM_EXCHANGE = 2
  integer(c_int32_t), parameter, public :: GR_LAW_THRESHOLD = 3
  integer(c_int32_t), parameter, public :: GR_LAW_VISCOELASTIC = 4
  integer(c_int32_t), parameter, public :: GR_PRECISION_F32 = 32
  integer(c_int32_t), parameter, public :: GR_PRECISION_F64 = 64
  integer(c_int32_t), parameter, public :: GR_PRECISION_DOUBLE_DOUBLE = 128
  integer(c_int32_t), parameter, public :: GR_ARRAY_SQUARE = 0
  integer(c_int32_t), parameter, public :: GR_ARRAY_TRIANGULAR = 1
  integer(c_int32_t), parameter, public :: GR_EVENT_NONE = 0
  integer(c_int32_t), parameter, public :: GR_EVENT_COLLISION = 1
  integer(c_int32_t), parameter, public :: GR_EVENT_CELL_CROSSING = 2
  integer(c_int32_t), parameter, public :: GR_EVENT_INVALIDATED = 3
  integer(c_int32_t), parameter, public :: GR_EVENT_WALL = 4
  integer(c_int32_t), parameter, public :: GR_EVENT_KICK = 5
  integer(c_int32_t), parameter, public :: GR_EVENT_SHEAR_WINDOW = 6
  integer(c_int32_t), parameter, public :: GR_AXIS_X = 0
  integer(c_int32_t), parameter, public :: GR_AXIS_Y = 1
  integer(c_int32_t), parameter, public :: GR_WALL_NONE = 0
  integer(c_int32_t), parameter, public :: GR_WALL_HARD = 1
  integer(c_int32_t), parameter, public :: GR_WALL_THERMAL = 2
  integer(c_int32_t), parameter, public :: GR_TRACE_HASHES = 0
  integer(c_int32_t), parameter, public :: GR_TRACE_COLLISIONS = 1
  integer(c_int32_t), parameter, public :: GR_TRACE_EVENTS = 2
  integer(c_int32_t), parameter, public :: GR_FIELD_NONE = 0
  integer(c_int32_t), parameter, public :: GR_FIELD_KIND = 1
  integer(c_int32_t), parameter, public :: GR_FIELD_DISKS = 2
  integer(c_int32_t), parameter, public :: GR_FIELD_TIME = 3
  integer(c_int32_t), parameter, public :: GR_FIELD_VELOCITY = 4
  integer(c_int32_t), parameter, public :: GR_FIELD_POSITION = 5
  integer(c_int32_t), parameter, public :: GR_FIELD_LAW = 6
  integer(c_int32_t), parameter, public :: GR_FIELD_PRECISION = 7
  integer(c_int32_t), parameter, public :: GR_FIELD_TRACE_HASH = 8
  integer(c_int32_t), parameter, public :: GR_FIELD_STATE_HASH = 9
  integer(c_int32_t), parameter, public :: GR_FIELD_COLLISIONS = 10
  integer(c_int32_t), parameter, public :: GR_FIELD_ENDED = 11
  integer(c_int32_t), parameter, public :: GR_VERSION_MAJOR = 0
  integer(c_int32_t), parameter, public :: GR_VERSION_MINOR = 2
  integer(c_int32_t), parameter, public :: GR_VERSION_PATCH = 0
  integer(c_int32_t), parameter, public :: GR_ABI_VERSION = 1
  !> An event budget that never runs out.
  integer(c_int64_t), parameter, public :: GR_UNLIMITED = -1_c_int64_t

  !> A scene being built.
  type, public :: gr_scene_t
     type(c_ptr) :: ptr = c_null_ptr
  end type gr_scene_t

  !> A running simulation.
  type, public :: gr_simulation_t
     type(c_ptr) :: ptr = c_null_ptr
  end type gr_simulation_t

  public :: gr_version, gr_check_abi, gr_status_string, gr_hex
  public :: gr_scene_new_lattice, gr_scene_new_given, gr_scene_from_simulation, gr_scene_destroy
  public :: gr_scene_set_box, gr_scene_set_restitution, gr_scene_set_tc, gr_scene_set_diameter
  public :: gr_scene_set_density, gr_scene_set_mass, gr_scene_set_per_disk, gr_scene_set_seed
  public :: gr_scene_set_kt, gr_scene_set_thermalise, gr_scene_set_arrangement
  public :: gr_scene_set_engine_options, gr_scene_set_precision, gr_precision
  public :: gr_simulation_new, gr_simulation_clone, gr_simulation_destroy
  public :: gr_step, gr_advance_to, gr_advance_collisions, gr_set_restitution, gr_collapse_info
  public :: gr_simulation_set_restitution, gr_simulation_set_tc
  public :: gr_scene_set_restitution_law, gr_simulation_set_restitution_law
  public :: gr_restitution_law, gr_restitution_coefficient
  public :: gr_scene_set_walls, gr_scene_set_gravity, gr_scene_set_thermostat
  public :: gr_scene_set_drive_seed, gr_wall_impulse, gr_potential_energy
  public :: gr_energy_injected, gr_wall_and_kick_counts, gr_scene_set_shear_rate
  public :: gr_collision_stress, gr_wall_heat, gr_shear_window_count
  public :: gr_scene_set_wall_speeds, gr_wall_traction, gr_scene_set_wall_vibration
  public :: gr_scene_set_roughness, gr_scene_set_spins, gr_spins, gr_rotational_energy
  public :: gr_angular_momentum, gr_checkpoint_to_file, gr_restore_from_file
  public :: gr_n, gr_time, gr_collisions, gr_kinetic_energy, gr_initial_energy
  public :: gr_collision_virial, gr_state_hash, gr_counters, gr_momentum, gr_box_size
  public :: gr_positions, gr_velocities, gr_diameters, gr_masses
  public :: gr_checkpoint, gr_restore

  ! ---- golden trajectories
  !> A run being recorded into a trace file.
  type, public :: gr_trace_recorder_t
     type(c_ptr) :: ptr = c_null_ptr
  end type gr_trace_recorder_t

  !> The C ABI's GrDivergence (disks 0-based, GR_NO_DISK for none; unknown
  !> numbers NaN): the layout of include/granular.h.
  type, bind(c) :: c_gr_divergence
     integer(c_int64_t) :: event
     integer(c_int32_t) :: exact
     integer(c_int64_t) :: last_agreeing
     integer(c_int64_t) :: collision
     integer(c_int32_t) :: field
     integer(c_size_t) :: disk
     integer(c_int32_t) :: component
     integer(c_int32_t) :: expected_kind
     integer(c_size_t) :: expected_disks(2)
     real(c_double) :: expected_time
     real(c_double) :: expected_value
     integer(c_int32_t) :: actual_kind
     integer(c_size_t) :: actual_disks(2)
     real(c_double) :: actual_time
     real(c_double) :: actual_value
     real(c_double) :: difference
     integer(c_int64_t) :: ulps
  end type c_gr_divergence

  !> The first divergence of two runs, as gr_trace_verify_file and
  !> gr_trace_diff_files report it: disks 1-based (0 = none), the component 1 (x)
  !> or 2 (y) (0 = none), exact .true. when `event` is known to be the first.
  type, public :: gr_divergence_t
     integer(c_int64_t) :: event = 0
     logical :: exact = .false.
     integer(c_int64_t) :: last_agreeing = 0
     integer(c_int64_t) :: collision = 0
     integer(c_int32_t) :: field = 0
     integer(c_int64_t) :: disk = 0
     integer(c_int32_t) :: component = 0
     integer(c_int32_t) :: expected_kind = 0, actual_kind = 0
     integer(c_int64_t) :: expected_disks(2) = 0, actual_disks(2) = 0
     real(c_double) :: expected_time = 0, actual_time = 0
     real(c_double) :: expected_value = 0, actual_value = 0, difference = 0
     integer(c_int64_t) :: ulps = 0
  end type gr_divergence_t

  public :: gr_trace_record_start, gr_trace_record_advance_collisions
  public :: gr_trace_record_set_restitution, gr_trace_record_finish, gr_trace_recorder_destroy
  public :: gr_trace_record_set_restitution_law
  public :: gr_trace_verify_file, gr_trace_diff_files

  ! ---- observables: constants and types
  integer(c_int32_t), parameter, public :: GR_CENTRAL_DISK_COUNTED = 1
  integer(c_int32_t), parameter, public :: GR_CENTRAL_DISK_NOT_COUNTED = 0
  integer(c_int32_t), parameter, public :: GR_TAU_INITIAL_ENERGY = 0
  integer(c_int32_t), parameter, public :: GR_TAU_CURRENT_ENERGY = 1
  integer(c_int64_t), parameter, public :: GR_PAPER_BULLETS = 10000
  ! Limits of host-supplied sizes (beyond them a call returns GR_ERR_INVALID_ARGUMENT).
  integer(c_int32_t), parameter, public :: GR_MAX_MOMENT_ORDER = 1024
  integer(c_size_t), parameter, public :: GR_MAX_BINS = 1048576
  integer(c_size_t), parameter, public :: GR_MAX_WAVE_VECTORS = 1048576
  integer(c_int64_t), parameter, public :: GR_MIN_BULLET_LIMIT = 1048576
  real(c_double), parameter, public :: GR_MAX_THERMALISE = 1.0e4_c_double
  real(c_double), parameter, public :: GR_DEFAULT_GAP = 0.1_c_double

  !> The clusters of one configuration (release with gr_clusters_destroy).
  type, public :: gr_clusters_t
     type(c_ptr) :: ptr = c_null_ptr
  end type gr_clusters_t

  !> GrClusterSummary: n_c, the largest cluster (its label 0-based, as in C) and
  !> how it wraps (1/0 flags), bonds, percolation.
  type, public, bind(c) :: gr_cluster_summary_t
     integer(c_size_t) :: disks = 0, count = 0, largest = 0, largest_label = 0
     integer(c_int64_t) :: bonds = 0
     integer(c_int32_t) :: largest_wraps_x = 0, largest_wraps_y = 0
     integer(c_int32_t) :: largest_wrap_rank = 0, percolates = 0
  end type gr_cluster_summary_t

  !> GrSample: the scalar state at one instant (one end of a window).
  type, public, bind(c) :: gr_sample_t
     real(c_double) :: time = 0
     integer(c_int64_t) :: collisions = 0
     real(c_double) :: virial = 0, kinetic_energy = 0, momentum_x = 0, momentum_y = 0
     real(c_double) :: total_mass = 0
     integer(c_size_t) :: n = 0
     real(c_double) :: lx = 0, ly = 0
  end type gr_sample_t

  public :: gr_clusters_new, gr_clusters_new_arrays, gr_clusters_destroy, gr_clusters_summary
  public :: gr_clusters_moments, gr_clusters_size_distribution, gr_clusters_labels
  public :: gr_observe_neighbourhood_histogram, gr_observe_neighbourhood_counts
  public :: gr_observe_neighbourhood_histogram_arrays
  public :: gr_observe_anti_percolation, gr_observe_anti_percolation_arrays
  public :: gr_observe_anti_percolation_mc
  public :: gr_observe_radial_distribution, gr_observe_radial_distribution_arrays
  public :: gr_observe_structure_factor, gr_observe_a2, gr_observe_temperature
  public :: gr_observe_collisions_per_particle, gr_observe_tau
  public :: gr_observe_sample, gr_observe_virial_pressure

  ! ---- the C ABI (private) ---------------------------------------------------
  interface
     function c_version() bind(c, name='gr_version') result(p)
       import :: c_ptr
       type(c_ptr) :: p
     end function c_version
     function c_status_string(status) bind(c, name='gr_status_string') result(p)
       import :: c_ptr, c_int32_t
       integer(c_int32_t), value :: status
       type(c_ptr) :: p
     end function c_status_string
     function c_check_abi(expected) bind(c, name='gr_check_abi') result(st)
       import :: c_int32_t
       integer(c_int32_t), value :: expected
       integer(c_int32_t) :: st
     end function c_check_abi
     function c_last_error_message(buf, len, written) bind(c, name='gr_last_error_message') &
          result(st)
       import :: c_ptr, c_size_t, c_int32_t
       type(c_ptr), value :: buf
       integer(c_size_t), value :: len
       integer(c_size_t), intent(out) :: written
       integer(c_int32_t) :: st
     end function c_last_error_message
     function c_scene_new_lattice(n, rho, out) bind(c, name='gr_scene_new_lattice') result(st)
       import :: c_size_t, c_double, c_ptr, c_int32_t
       integer(c_size_t), value :: n
       real(c_double), value :: rho
       type(c_ptr), intent(out) :: out
       integer(c_int32_t) :: st
     end function c_scene_new_lattice
     function c_scene_new_given(n, positions, velocities, out) &
          bind(c, name='gr_scene_new_given') result(st)
       import :: c_size_t, c_double, c_ptr, c_int32_t
       integer(c_size_t), value :: n
       real(c_double), intent(in) :: positions(*), velocities(*)
       type(c_ptr), intent(out) :: out
       integer(c_int32_t) :: st
     end function c_scene_new_given
     function c_scene_from_simulation(sim, out) bind(c, name='gr_scene_from_simulation') &
          result(st)
       import :: c_ptr, c_int32_t
       type(c_ptr), value :: sim
       type(c_ptr), intent(out) :: out
       integer(c_int32_t) :: st
     end function c_scene_from_simulation
     function c_scene_destroy(scene) bind(c, name='gr_scene_destroy') result(st)
       import :: c_ptr, c_int32_t
       type(c_ptr), value :: scene
       integer(c_int32_t) :: st
     end function c_scene_destroy
     function c_scene_set_box(scene, lx, ly) bind(c, name='gr_scene_set_box') result(st)
       import :: c_ptr, c_double, c_int32_t
       type(c_ptr), value :: scene
       real(c_double), value :: lx, ly
       integer(c_int32_t) :: st
     end function c_scene_set_box
     function c_scene_set_restitution(scene, model, value) &
          bind(c, name='gr_scene_set_restitution') result(st)
       import :: c_ptr, c_double, c_int32_t
       type(c_ptr), value :: scene
       integer(c_int32_t), value :: model
       real(c_double), value :: value
       integer(c_int32_t) :: st
     end function c_scene_set_restitution
     function c_scene_set_restitution_law(scene, model, p1, p2) &
          bind(c, name='gr_scene_set_restitution_law') result(st)
       import :: c_ptr, c_double, c_int32_t
       type(c_ptr), value :: scene
       integer(c_int32_t), value :: model
       real(c_double), value :: p1, p2
       integer(c_int32_t) :: st
     end function c_scene_set_restitution_law
     function c_restitution_coefficient(model, p1, p2, v_n, epsilon) &
          bind(c, name='gr_restitution_coefficient') result(st)
       import :: c_double, c_int32_t
       integer(c_int32_t), value :: model
       real(c_double), value :: p1, p2, v_n
       real(c_double), intent(out) :: epsilon
       integer(c_int32_t) :: st
     end function c_restitution_coefficient
     function c_scene_set_double(scene, x) bind(c, name='gr_scene_set_tc') result(st)
       import :: c_ptr, c_double, c_int32_t
       type(c_ptr), value :: scene
       real(c_double), value :: x
       integer(c_int32_t) :: st
     end function c_scene_set_double
     function c_scene_set_diameter(scene, x) bind(c, name='gr_scene_set_diameter') result(st)
       import :: c_ptr, c_double, c_int32_t
       type(c_ptr), value :: scene
       real(c_double), value :: x
       integer(c_int32_t) :: st
     end function c_scene_set_diameter
     function c_scene_set_density(scene, x) bind(c, name='gr_scene_set_density') result(st)
       import :: c_ptr, c_double, c_int32_t
       type(c_ptr), value :: scene
       real(c_double), value :: x
       integer(c_int32_t) :: st
     end function c_scene_set_density
     function c_scene_set_mass(scene, x) bind(c, name='gr_scene_set_mass') result(st)
       import :: c_ptr, c_double, c_int32_t
       type(c_ptr), value :: scene
       real(c_double), value :: x
       integer(c_int32_t) :: st
     end function c_scene_set_mass
     function c_scene_set_kt(scene, x) bind(c, name='gr_scene_set_kt') result(st)
       import :: c_ptr, c_double, c_int32_t
       type(c_ptr), value :: scene
       real(c_double), value :: x
       integer(c_int32_t) :: st
     end function c_scene_set_kt
     function c_scene_set_thermalise(scene, x) bind(c, name='gr_scene_set_thermalise') &
          result(st)
       import :: c_ptr, c_double, c_int32_t
       type(c_ptr), value :: scene
       real(c_double), value :: x
       integer(c_int32_t) :: st
     end function c_scene_set_thermalise
     function c_scene_set_per_disk(scene, diameters, masses, n) &
          bind(c, name='gr_scene_set_per_disk') result(st)
       import :: c_ptr, c_size_t, c_int32_t
       type(c_ptr), value :: scene, diameters, masses
       integer(c_size_t), value :: n
       integer(c_int32_t) :: st
     end function c_scene_set_per_disk
     function c_scene_set_seed(scene, seed) bind(c, name='gr_scene_set_seed') result(st)
       import :: c_ptr, c_int64_t, c_int32_t
       type(c_ptr), value :: scene
       integer(c_int64_t), value :: seed
       integer(c_int32_t) :: st
     end function c_scene_set_seed
     function c_scene_set_arrangement(scene, a) bind(c, name='gr_scene_set_arrangement') &
          result(st)
       import :: c_ptr, c_int32_t
       type(c_ptr), value :: scene
       integer(c_int32_t), value :: a
       integer(c_int32_t) :: st
     end function c_scene_set_arrangement
     function c_scene_set_engine_options(scene, cell_factor, max_cells_per_disk, collapse_rel, &
          collapse_limit) bind(c, name='gr_scene_set_engine_options') result(st)
       import :: c_ptr, c_double, c_int32_t
       type(c_ptr), value :: scene
       real(c_double), value :: cell_factor, max_cells_per_disk, collapse_rel
       integer(c_int32_t), value :: collapse_limit
       integer(c_int32_t) :: st
     end function c_scene_set_engine_options
     function c_simulation_new(scene, out) bind(c, name='gr_simulation_new') result(st)
       import :: c_ptr, c_int32_t
       type(c_ptr), value :: scene
       type(c_ptr), intent(out) :: out
       integer(c_int32_t) :: st
     end function c_simulation_new
     function c_simulation_clone(sim, out) bind(c, name='gr_simulation_clone') result(st)
       import :: c_ptr, c_int32_t
       type(c_ptr), value :: sim
       type(c_ptr), intent(out) :: out
       integer(c_int32_t) :: st
     end function c_simulation_clone
     function c_simulation_destroy(sim) bind(c, name='gr_simulation_destroy') result(st)
       import :: c_ptr, c_int32_t
       type(c_ptr), value :: sim
       integer(c_int32_t) :: st
     end function c_simulation_destroy
     function c_step(sim, kind, a, b) bind(c, name='gr_step') result(st)
       import :: c_ptr, c_int32_t, c_size_t
       type(c_ptr), value :: sim
       integer(c_int32_t), intent(out) :: kind
       integer(c_size_t), intent(out) :: a, b
       integer(c_int32_t) :: st
     end function c_step
     function c_advance_to_bounded(sim, t, max_events) bind(c, name='gr_advance_to_bounded') &
          result(st)
       import :: c_ptr, c_double, c_int64_t, c_int32_t
       type(c_ptr), value :: sim
       real(c_double), value :: t
       integer(c_int64_t), value :: max_events
       integer(c_int32_t) :: st
     end function c_advance_to_bounded
     function c_advance_collisions_bounded(sim, n, max_events) &
          bind(c, name='gr_advance_collisions_bounded') result(st)
       import :: c_ptr, c_int64_t, c_int32_t
       type(c_ptr), value :: sim
       integer(c_int64_t), value :: n, max_events
       integer(c_int32_t) :: st
     end function c_advance_collisions_bounded
     function c_set_restitution(sim, model, value, tc) bind(c, name='gr_set_restitution') &
          result(st)
       import :: c_ptr, c_int32_t, c_double
       type(c_ptr), value :: sim
       integer(c_int32_t), value :: model
       real(c_double), value :: value, tc
       integer(c_int32_t) :: st
     end function c_set_restitution
     function c_simulation_set_restitution(sim, model, value) &
          bind(c, name='gr_simulation_set_restitution') result(st)
       import :: c_ptr, c_int32_t, c_double
       type(c_ptr), value :: sim
       integer(c_int32_t), value :: model
       real(c_double), value :: value
       integer(c_int32_t) :: st
     end function c_simulation_set_restitution
     function c_simulation_set_restitution_law(sim, model, p1, p2) &
          bind(c, name='gr_simulation_set_restitution_law') result(st)
       import :: c_ptr, c_int32_t, c_double
       type(c_ptr), value :: sim
       integer(c_int32_t), value :: model
       real(c_double), value :: p1, p2
       integer(c_int32_t) :: st
     end function c_simulation_set_restitution_law
     function c_restitution_law(sim, model, p1, p2, tc) bind(c, name='gr_restitution_law') &
          result(st)
       import :: c_ptr, c_int32_t, c_double
       type(c_ptr), value :: sim
       integer(c_int32_t), intent(out) :: model
       real(c_double), intent(out) :: p1, p2, tc
       integer(c_int32_t) :: st
     end function c_restitution_law
     function c_simulation_set_tc(sim, tc) bind(c, name='gr_simulation_set_tc') result(st)
       import :: c_ptr, c_int32_t, c_double
       type(c_ptr), value :: sim
       real(c_double), value :: tc
       integer(c_int32_t) :: st
     end function c_simulation_set_tc
     function c_collapse_info(sim, detected, time, a, b, burst, stall_dt) &
          bind(c, name='gr_collapse_info') result(st)
       import :: c_ptr, c_int32_t, c_double, c_size_t
       type(c_ptr), value :: sim
       integer(c_int32_t), intent(out) :: detected, burst
       real(c_double), intent(out) :: time, stall_dt
       integer(c_size_t), intent(out) :: a, b
       integer(c_int32_t) :: st
     end function c_collapse_info
     function c_scene_set_precision(scene, p) bind(c, name='gr_scene_set_precision') result(st)
       import :: c_ptr, c_int32_t
       type(c_ptr), value :: scene
       integer(c_int32_t), value :: p
       integer(c_int32_t) :: st
     end function c_scene_set_precision
     function c_precision(sim, out) bind(c, name='gr_precision') result(st)
       import :: c_ptr, c_int32_t
       type(c_ptr), value :: sim
       integer(c_int32_t), intent(out) :: out
       integer(c_int32_t) :: st
     end function c_precision
     function c_n(sim, out) bind(c, name='gr_n') result(st)
       import :: c_ptr, c_size_t, c_int32_t
       type(c_ptr), value :: sim
       integer(c_size_t), intent(out) :: out
       integer(c_int32_t) :: st
     end function c_n
     function c_time(sim, out) bind(c, name='gr_time') result(st)
       import :: c_ptr, c_double, c_int32_t
       type(c_ptr), value :: sim
       real(c_double), intent(out) :: out
       integer(c_int32_t) :: st
     end function c_time
     function c_kinetic_energy(sim, out) bind(c, name='gr_kinetic_energy') result(st)
       import :: c_ptr, c_double, c_int32_t
       type(c_ptr), value :: sim
       real(c_double), intent(out) :: out
       integer(c_int32_t) :: st
     end function c_kinetic_energy
     function c_initial_energy(sim, out) bind(c, name='gr_initial_energy') result(st)
       import :: c_ptr, c_double, c_int32_t
       type(c_ptr), value :: sim
       real(c_double), intent(out) :: out
       integer(c_int32_t) :: st
     end function c_initial_energy
     function c_collision_virial(sim, out) bind(c, name='gr_collision_virial') result(st)
       import :: c_ptr, c_double, c_int32_t
       type(c_ptr), value :: sim
       real(c_double), intent(out) :: out
       integer(c_int32_t) :: st
     end function c_collision_virial
     function c_collisions(sim, out) bind(c, name='gr_collisions') result(st)
       import :: c_ptr, c_int64_t, c_int32_t
       type(c_ptr), value :: sim
       integer(c_int64_t), intent(out) :: out
       integer(c_int32_t) :: st
     end function c_collisions
     function c_state_hash(sim, out) bind(c, name='gr_state_hash') result(st)
       import :: c_ptr, c_int64_t, c_int32_t
       type(c_ptr), value :: sim
       integer(c_int64_t), intent(out) :: out
       integer(c_int32_t) :: st
     end function c_state_hash
     function c_counters(sim, collisions, crossings, invalidated, rebases) &
          bind(c, name='gr_counters') result(st)
       import :: c_ptr, c_int64_t, c_int32_t
       type(c_ptr), value :: sim
       integer(c_int64_t), intent(out) :: collisions, crossings, invalidated, rebases
       integer(c_int32_t) :: st
     end function c_counters
     function c_momentum(sim, px, py) bind(c, name='gr_momentum') result(st)
       import :: c_ptr, c_double, c_int32_t
       type(c_ptr), value :: sim
       real(c_double), intent(out) :: px, py
       integer(c_int32_t) :: st
     end function c_momentum
     function c_box_size(sim, lx, ly) bind(c, name='gr_box_size') result(st)
       import :: c_ptr, c_double, c_int32_t
       type(c_ptr), value :: sim
       real(c_double), intent(out) :: lx, ly
       integer(c_int32_t) :: st
     end function c_box_size
     function c_positions(sim, buf, len, written) bind(c, name='gr_positions') result(st)
       import :: c_ptr, c_double, c_size_t, c_int32_t
       type(c_ptr), value :: sim
       real(c_double), intent(out) :: buf(*)
       integer(c_size_t), value :: len
       integer(c_size_t), intent(out) :: written
       integer(c_int32_t) :: st
     end function c_positions
     function c_velocities(sim, buf, len, written) bind(c, name='gr_velocities') result(st)
       import :: c_ptr, c_double, c_size_t, c_int32_t
       type(c_ptr), value :: sim
       real(c_double), intent(out) :: buf(*)
       integer(c_size_t), value :: len
       integer(c_size_t), intent(out) :: written
       integer(c_int32_t) :: st
     end function c_velocities
     function c_diameters(sim, buf, len, written) bind(c, name='gr_diameters') result(st)
       import :: c_ptr, c_double, c_size_t, c_int32_t
       type(c_ptr), value :: sim
       real(c_double), intent(out) :: buf(*)
       integer(c_size_t), value :: len
       integer(c_size_t), intent(out) :: written
       integer(c_int32_t) :: st
     end function c_diameters
     function c_masses(sim, buf, len, written) bind(c, name='gr_masses') result(st)
       import :: c_ptr, c_double, c_size_t, c_int32_t
       type(c_ptr), value :: sim
       real(c_double), intent(out) :: buf(*)
       integer(c_size_t), value :: len
       integer(c_size_t), intent(out) :: written
       integer(c_int32_t) :: st
     end function c_masses
     function c_checkpoint_size(sim, buf, len, written) bind(c, name='gr_checkpoint') result(st)
       import :: c_ptr, c_size_t, c_int32_t
       type(c_ptr), value :: sim, buf
       integer(c_size_t), value :: len
       integer(c_size_t), intent(out) :: written
       integer(c_int32_t) :: st
     end function c_checkpoint_size
     function c_checkpoint(sim, buf, len, written) bind(c, name='gr_checkpoint') result(st)
       import :: c_ptr, c_int8_t, c_size_t, c_int32_t
       type(c_ptr), value :: sim
       integer(c_int8_t), intent(out) :: buf(*)
       integer(c_size_t), value :: len
       integer(c_size_t), intent(out) :: written
       integer(c_int32_t) :: st
     end function c_checkpoint
     function c_restore(buf, len, out) bind(c, name='gr_restore') result(st)
       import :: c_ptr, c_int8_t, c_size_t, c_int32_t
       integer(c_int8_t), intent(in) :: buf(*)
       integer(c_size_t), value :: len
       type(c_ptr), intent(out) :: out
       integer(c_int32_t) :: st
     end function c_restore
     function c_checkpoint_to_file(sim, path) bind(c, name='gr_checkpoint_to_file') result(st)
       import :: c_ptr, c_char, c_int32_t
       type(c_ptr), value :: sim
       character(kind=c_char), intent(in) :: path(*)
       integer(c_int32_t) :: st
     end function c_checkpoint_to_file
     function c_restore_from_file(path, out) bind(c, name='gr_restore_from_file') result(st)
       import :: c_ptr, c_char, c_int32_t
       character(kind=c_char), intent(in) :: path(*)
       type(c_ptr), intent(out) :: out
       integer(c_int32_t) :: st
     end function c_restore_from_file
     ! ---- observables
     function c_clusters_new(sim, gap, out) bind(c, name='gr_clusters_new') result(st)
       import :: c_ptr, c_double, c_int32_t
       type(c_ptr), value :: sim
       real(c_double), value :: gap
       type(c_ptr), intent(out) :: out
       integer(c_int32_t) :: st
     end function c_clusters_new
     function c_clusters_new_arrays(positions, n, lx, ly, diameters, diameter, gap, out) &
          bind(c, name='gr_clusters_new_arrays') result(st)
       import :: c_ptr, c_size_t, c_double, c_int32_t
       type(c_ptr), value :: positions, diameters
       integer(c_size_t), value :: n
       real(c_double), value :: lx, ly, diameter, gap
       type(c_ptr), intent(out) :: out
       integer(c_int32_t) :: st
     end function c_clusters_new_arrays
     function c_clusters_destroy(c) bind(c, name='gr_clusters_destroy') result(st)
       import :: c_ptr, c_int32_t
       type(c_ptr), value :: c
       integer(c_int32_t) :: st
     end function c_clusters_destroy
     function c_clusters_summary(c, out) bind(c, name='gr_clusters_summary') result(st)
       import :: c_ptr, c_int32_t, gr_cluster_summary_t
       type(c_ptr), value :: c
       type(gr_cluster_summary_t), intent(out) :: out
       integer(c_int32_t) :: st
     end function c_clusters_summary
     function c_clusters_moments(c, max_order, buf, len, written) &
          bind(c, name='gr_clusters_moments') result(st)
       import :: c_ptr, c_int32_t, c_double, c_size_t
       type(c_ptr), value :: c
       integer(c_int32_t), value :: max_order
       real(c_double), intent(out) :: buf(*)
       integer(c_size_t), value :: len
       integer(c_size_t), intent(out) :: written
       integer(c_int32_t) :: st
     end function c_clusters_moments
     function c_clusters_size_distribution(c, buf, len, written) &
          bind(c, name='gr_clusters_size_distribution') result(st)
       import :: c_ptr, c_int32_t, c_size_t
       type(c_ptr), value :: c, buf
       integer(c_size_t), value :: len
       integer(c_size_t), intent(out) :: written
       integer(c_int32_t) :: st
     end function c_clusters_size_distribution
     function c_clusters_labels(c, buf, len, written) bind(c, name='gr_clusters_labels') &
          result(st)
       import :: c_ptr, c_int32_t, c_size_t
       type(c_ptr), value :: c, buf
       integer(c_size_t), value :: len
       integer(c_size_t), intent(out) :: written
       integer(c_int32_t) :: st
     end function c_clusters_labels
     function c_neighbourhood_histogram(sim, alpha, central, buf, len, written) &
          bind(c, name='gr_observe_neighbourhood_histogram') result(st)
       import :: c_ptr, c_double, c_int32_t, c_size_t
       type(c_ptr), value :: sim, buf
       real(c_double), value :: alpha
       integer(c_int32_t), value :: central
       integer(c_size_t), value :: len
       integer(c_size_t), intent(out) :: written
       integer(c_int32_t) :: st
     end function c_neighbourhood_histogram
     function c_neighbourhood_counts(sim, alpha, central, buf, len, written) &
          bind(c, name='gr_observe_neighbourhood_counts') result(st)
       import :: c_ptr, c_double, c_int32_t, c_size_t
       type(c_ptr), value :: sim, buf
       real(c_double), value :: alpha
       integer(c_int32_t), value :: central
       integer(c_size_t), value :: len
       integer(c_size_t), intent(out) :: written
       integer(c_int32_t) :: st
     end function c_neighbourhood_counts
     function c_neighbourhood_histogram_arrays(positions, n, lx, ly, diameters, diameter, &
          alpha, central, buf, len, written) &
          bind(c, name='gr_observe_neighbourhood_histogram_arrays') result(st)
       import :: c_ptr, c_double, c_int32_t, c_size_t
       type(c_ptr), value :: positions, diameters, buf
       integer(c_size_t), value :: n, len
       real(c_double), value :: lx, ly, diameter, alpha
       integer(c_int32_t), value :: central
       integer(c_size_t), intent(out) :: written
       integer(c_int32_t) :: st
     end function c_neighbourhood_histogram_arrays
     function c_anti_percolation(sim, sigma_b, count, out) &
          bind(c, name='gr_observe_anti_percolation') result(st)
       import :: c_ptr, c_double, c_size_t, c_int32_t
       type(c_ptr), value :: sim
       real(c_double), intent(in) :: sigma_b(*)
       integer(c_size_t), value :: count
       real(c_double), intent(out) :: out(*)
       integer(c_int32_t) :: st
     end function c_anti_percolation
     function c_anti_percolation_arrays(positions, n, lx, ly, diameters, diameter, sigma_b, &
          count, out) bind(c, name='gr_observe_anti_percolation_arrays') result(st)
       import :: c_ptr, c_double, c_size_t, c_int32_t
       type(c_ptr), value :: positions, diameters
       integer(c_size_t), value :: n, count
       real(c_double), value :: lx, ly, diameter
       real(c_double), intent(in) :: sigma_b(*)
       real(c_double), intent(out) :: out(*)
       integer(c_int32_t) :: st
     end function c_anti_percolation_arrays
     function c_anti_percolation_mc(sim, sigma_b, count, bullets, seed, p, std_error) &
          bind(c, name='gr_observe_anti_percolation_mc') result(st)
       import :: c_ptr, c_double, c_size_t, c_int64_t, c_int32_t
       type(c_ptr), value :: sim
       real(c_double), intent(in) :: sigma_b(*)
       integer(c_size_t), value :: count
       integer(c_int64_t), value :: bullets, seed
       real(c_double), intent(out) :: p(*), std_error(*)
       integer(c_int32_t) :: st
     end function c_anti_percolation_mc
     function c_radial_distribution(sim, r_min, r_max, bins, buf, len, written) &
          bind(c, name='gr_observe_radial_distribution') result(st)
       import :: c_ptr, c_double, c_size_t, c_int32_t
       type(c_ptr), value :: sim
       real(c_double), value :: r_min, r_max
       integer(c_size_t), value :: bins, len
       real(c_double), intent(out) :: buf(*)
       integer(c_size_t), intent(out) :: written
       integer(c_int32_t) :: st
     end function c_radial_distribution
     function c_radial_distribution_arrays(positions, n, lx, ly, diameters, diameter, r_min, &
          r_max, bins, buf, len, written) &
          bind(c, name='gr_observe_radial_distribution_arrays') result(st)
       import :: c_ptr, c_double, c_size_t, c_int32_t
       type(c_ptr), value :: positions, diameters
       integer(c_size_t), value :: n, bins, len
       real(c_double), value :: lx, ly, diameter, r_min, r_max
       real(c_double), intent(out) :: buf(*)
       integer(c_size_t), intent(out) :: written
       integer(c_int32_t) :: st
     end function c_radial_distribution_arrays
     function c_structure_factor(sim, k_max, buf, len, written) &
          bind(c, name='gr_observe_structure_factor') result(st)
       import :: c_ptr, c_double, c_size_t, c_int32_t
       type(c_ptr), value :: sim, buf
       real(c_double), value :: k_max
       integer(c_size_t), value :: len
       integer(c_size_t), intent(out) :: written
       integer(c_int32_t) :: st
     end function c_structure_factor
     function c_observe_a2(sim, out) bind(c, name='gr_observe_a2') result(st)
       import :: c_ptr, c_double, c_int32_t
       type(c_ptr), value :: sim
       real(c_double), intent(out) :: out
       integer(c_int32_t) :: st
     end function c_observe_a2
     function c_observe_temperature(sim, out) bind(c, name='gr_observe_temperature') result(st)
       import :: c_ptr, c_double, c_int32_t
       type(c_ptr), value :: sim
       real(c_double), intent(out) :: out
       integer(c_int32_t) :: st
     end function c_observe_temperature
     function c_observe_collisions_per_particle(sim, out) &
          bind(c, name='gr_observe_collisions_per_particle') result(st)
       import :: c_ptr, c_double, c_int32_t
       type(c_ptr), value :: sim
       real(c_double), intent(out) :: out
       integer(c_int32_t) :: st
     end function c_observe_collisions_per_particle
     function c_observe_tau(sim, convention, out) bind(c, name='gr_observe_tau') result(st)
       import :: c_ptr, c_double, c_int32_t
       type(c_ptr), value :: sim
       integer(c_int32_t), value :: convention
       real(c_double), intent(out) :: out
       integer(c_int32_t) :: st
     end function c_observe_tau
     function c_observe_sample(sim, out) bind(c, name='gr_observe_sample') result(st)
       import :: c_ptr, c_int32_t, gr_sample_t
       type(c_ptr), value :: sim
       type(gr_sample_t), intent(out) :: out
       integer(c_int32_t) :: st
     end function c_observe_sample
     function c_observe_virial_pressure(a, b, pressure, kt, z) &
          bind(c, name='gr_observe_virial_pressure') result(st)
       import :: c_double, c_int32_t, gr_sample_t
       type(gr_sample_t), intent(in) :: a, b
       real(c_double), intent(out) :: pressure, kt, z
       integer(c_int32_t) :: st
     end function c_observe_virial_pressure
     ! Walls, gravity and driving.
     function c_scene_set_walls(scene, axis, lk, lv, uk, uv) &
          bind(c, name='gr_scene_set_walls') result(st)
       import :: c_ptr, c_double, c_int32_t
       type(c_ptr), value :: scene
       integer(c_int32_t), value :: axis, lk, uk
       real(c_double), value :: lv, uv
       integer(c_int32_t) :: st
     end function c_scene_set_walls
     function c_scene_set_wall_speeds(scene, axis, lower, upper) &
          bind(c, name='gr_scene_set_wall_speeds') result(st)
       import :: c_ptr, c_double, c_int32_t
       type(c_ptr), value :: scene
       integer(c_int32_t), value :: axis
       real(c_double), value :: lower, upper
       integer(c_int32_t) :: st
     end function c_scene_set_wall_speeds
     function c_scene_set_wall_vibration(scene, axis, la, lf, ua, uf) &
          bind(c, name='gr_scene_set_wall_vibration') result(st)
       import :: c_ptr, c_double, c_int32_t
       type(c_ptr), value :: scene
       integer(c_int32_t), value :: axis
       real(c_double), value :: la, lf, ua, uf
       integer(c_int32_t) :: st
     end function c_scene_set_wall_vibration
     function c_scene_set_gravity(scene, gx, gy) bind(c, name='gr_scene_set_gravity') result(st)
       import :: c_ptr, c_double, c_int32_t
       type(c_ptr), value :: scene
       real(c_double), value :: gx, gy
       integer(c_int32_t) :: st
     end function c_scene_set_gravity
     function c_scene_set_thermostat(scene, rate, strength) &
          bind(c, name='gr_scene_set_thermostat') result(st)
       import :: c_ptr, c_double, c_int32_t
       type(c_ptr), value :: scene
       real(c_double), value :: rate, strength
       integer(c_int32_t) :: st
     end function c_scene_set_thermostat
     function c_scene_set_drive_seed(scene, seed) bind(c, name='gr_scene_set_drive_seed') result(st)
       import :: c_ptr, c_int64_t, c_int32_t
       type(c_ptr), value :: scene
       integer(c_int64_t), value :: seed
       integer(c_int32_t) :: st
     end function c_scene_set_drive_seed
     function c_scene_set_shear_rate(scene, rate) bind(c, name='gr_scene_set_shear_rate') result(st)
       import :: c_ptr, c_double, c_int32_t
       type(c_ptr), value :: scene
       real(c_double), value :: rate
       integer(c_int32_t) :: st
     end function c_scene_set_shear_rate
     function c_scene_set_roughness(scene, beta, q) bind(c, name='gr_scene_set_roughness') result(st)
       import :: c_ptr, c_double, c_int32_t
       type(c_ptr), value :: scene
       real(c_double), value :: beta, q
       integer(c_int32_t) :: st
     end function c_scene_set_roughness
     function c_scene_set_spins(scene, w, n) bind(c, name='gr_scene_set_spins') result(st)
       import :: c_ptr, c_double, c_size_t, c_int32_t
       type(c_ptr), value :: scene
       real(c_double), intent(in) :: w(*)
       integer(c_size_t), value :: n
       integer(c_int32_t) :: st
     end function c_scene_set_spins
     function c_spins(sim, buf, len, written) bind(c, name='gr_spins') result(st)
       import :: c_ptr, c_double, c_size_t, c_int32_t
       type(c_ptr), value :: sim
       real(c_double), intent(out) :: buf(*)
       integer(c_size_t), value :: len
       integer(c_size_t), intent(out) :: written
       integer(c_int32_t) :: st
     end function c_spins
     function c_rotational_energy(sim, out) bind(c, name='gr_rotational_energy') result(st)
       import :: c_ptr, c_double, c_int32_t
       type(c_ptr), value :: sim
       real(c_double), intent(out) :: out
       integer(c_int32_t) :: st
     end function c_rotational_energy
     function c_angular_momentum(sim, out) bind(c, name='gr_angular_momentum') result(st)
       import :: c_ptr, c_double, c_int32_t
       type(c_ptr), value :: sim
       real(c_double), intent(out) :: out
       integer(c_int32_t) :: st
     end function c_angular_momentum
     function c_collision_stress(sim, out, offset) bind(c, name='gr_collision_stress') result(st)
       import :: c_ptr, c_double, c_int32_t
       type(c_ptr), value :: sim
       real(c_double), intent(out) :: out(3), offset
       integer(c_int32_t) :: st
     end function c_collision_stress
     function c_wall_impulse(sim, out) bind(c, name='gr_wall_impulse') result(st)
       import :: c_ptr, c_double, c_int32_t
       type(c_ptr), value :: sim
       real(c_double), intent(out) :: out(4)
       integer(c_int32_t) :: st
     end function c_wall_impulse
     function c_potential_energy(sim, out) bind(c, name='gr_potential_energy') result(st)
       import :: c_ptr, c_double, c_int32_t
       type(c_ptr), value :: sim
       real(c_double), intent(out) :: out
       integer(c_int32_t) :: st
     end function c_potential_energy
     function c_energy_injected(sim, out) bind(c, name='gr_energy_injected') result(st)
       import :: c_ptr, c_double, c_int32_t
       type(c_ptr), value :: sim
       real(c_double), intent(out) :: out
       integer(c_int32_t) :: st
     end function c_energy_injected
     function c_wall_and_kick_counts(sim, walls, kicks) &
          bind(c, name='gr_wall_and_kick_counts') result(st)
       import :: c_ptr, c_int64_t, c_int32_t
       type(c_ptr), value :: sim
       integer(c_int64_t), intent(out) :: walls, kicks
       integer(c_int32_t) :: st
     end function c_wall_and_kick_counts
     function c_wall_heat(sim, out) bind(c, name='gr_wall_heat') result(st)
       import :: c_ptr, c_double, c_int32_t
       type(c_ptr), value :: sim
       real(c_double), intent(out) :: out(4)
       integer(c_int32_t) :: st
     end function c_wall_heat
     function c_wall_traction(sim, out) bind(c, name='gr_wall_traction') result(st)
       import :: c_ptr, c_double, c_int32_t
       type(c_ptr), value :: sim
       real(c_double), intent(out) :: out(4)
       integer(c_int32_t) :: st
     end function c_wall_traction
     function c_shear_window_count(sim, out) bind(c, name='gr_shear_window_count') result(st)
       import :: c_ptr, c_int64_t, c_int32_t
       type(c_ptr), value :: sim
       integer(c_int64_t), intent(out) :: out
       integer(c_int32_t) :: st
     end function c_shear_window_count
     ! ---- golden trajectories
     function c_trace_record_start(sim, path, detail, hash_every, checkpoint_every, scene, out) &
          bind(c, name='gr_trace_record_start') result(st)
       import :: c_ptr, c_char, c_int32_t, c_int64_t
       type(c_ptr), value :: sim
       character(kind=c_char), intent(in) :: path(*), scene(*)
       integer(c_int32_t), value :: detail
       integer(c_int64_t), value :: hash_every, checkpoint_every
       type(c_ptr), intent(out) :: out
       integer(c_int32_t) :: st
     end function c_trace_record_start
     function c_trace_record_advance_collisions(rec, n) &
          bind(c, name='gr_trace_record_advance_collisions') result(st)
       import :: c_ptr, c_int32_t, c_int64_t
       type(c_ptr), value :: rec
       integer(c_int64_t), value :: n
       integer(c_int32_t) :: st
     end function c_trace_record_advance_collisions
     function c_trace_record_set_restitution(rec, model, value, tc) &
          bind(c, name='gr_trace_record_set_restitution') result(st)
       import :: c_ptr, c_int32_t, c_double
       type(c_ptr), value :: rec
       integer(c_int32_t), value :: model
       real(c_double), value :: value, tc
       integer(c_int32_t) :: st
     end function c_trace_record_set_restitution
     function c_trace_record_set_restitution_law(rec, model, p1, p2, tc) &
          bind(c, name='gr_trace_record_set_restitution_law') result(st)
       import :: c_ptr, c_int32_t, c_double
       type(c_ptr), value :: rec
       integer(c_int32_t), value :: model
       real(c_double), value :: p1, p2, tc
       integer(c_int32_t) :: st
     end function c_trace_record_set_restitution_law
     function c_trace_record_finish(rec, sim) bind(c, name='gr_trace_record_finish') result(st)
       import :: c_ptr, c_int32_t
       type(c_ptr), value :: rec
       type(c_ptr), intent(out) :: sim
       integer(c_int32_t) :: st
     end function c_trace_record_finish
     function c_trace_recorder_destroy(rec) bind(c, name='gr_trace_recorder_destroy') result(st)
       import :: c_ptr, c_int32_t
       type(c_ptr), value :: rec
       integer(c_int32_t) :: st
     end function c_trace_recorder_destroy
     function c_trace_verify_file(path, out) bind(c, name='gr_trace_verify_file') result(st)
       import :: c_char, c_int32_t, c_gr_divergence
       character(kind=c_char), intent(in) :: path(*)
       type(c_gr_divergence), intent(out) :: out
       integer(c_int32_t) :: st
     end function c_trace_verify_file
     function c_trace_diff_files(a, b, out) bind(c, name='gr_trace_diff_files') result(st)
       import :: c_char, c_int32_t, c_gr_divergence
       character(kind=c_char), intent(in) :: a(*), b(*)
       type(c_gr_divergence), intent(out) :: out
       integer(c_int32_t) :: st
     end function c_trace_diff_files
  end interface

contains

  ! ---- helpers ----------------------------------------------------------------

  !> A C string owned by the library as a Fortran string.
  function from_c_string(p) result(s)
    type(c_ptr), intent(in) :: p
    character(len=:), allocatable :: s
    character(kind=c_char), pointer :: chars(:)
    integer :: n, i
    if (.not. c_associated(p)) then
       s = ''
       return
    end if
    call c_f_pointer(p, chars, [4096])
    n = 0
    do while (n < 4096)
       if (chars(n + 1) == c_null_char) exit
       n = n + 1
    end do
    allocate (character(len=n) :: s)
    do i = 1, n
       s(i:i) = chars(i)
    end do
  end function from_c_string

  !> The calling thread's last error message ('' after GR_OK).
  !>
  !> The wrappers assign it to their own `message` argument (`if (present(message))
  !> message = last_message()`) rather than forwarding that optional deferred-length
  !> argument to a helper: gfortran 12 does not pass a forwarded one's new length
  !> back. The size query passes NULL, as the C convention asks.
  function last_message() result(m)
    character(len=:), allocatable :: m
    character(kind=c_char), allocatable, target :: buf(:)
    integer(c_size_t) :: nbytes, written
    integer(c_int32_t) :: st
    integer :: i
    m = ''
    nbytes = 0
    st = c_last_error_message(c_null_ptr, 0_c_size_t, nbytes)
    if (st /= GR_OK .or. nbytes <= 1) return
    allocate (buf(nbytes))
    written = 0
    st = c_last_error_message(c_loc(buf), nbytes, written)
    if (st /= GR_OK) return
    deallocate (m)
    allocate (character(len=nbytes - 1) :: m)
    do i = 1, int(nbytes) - 1
       m(i:i) = buf(i)
    end do
  end function last_message

  ! ---- version and status -----------------------------------------------------

  !> The library version, e.g. "0.2.0".
  function gr_version() result(v)
    character(len=:), allocatable :: v
    v = from_c_string(c_version())
  end function gr_version

  !> The name and description of a status.
  function gr_status_string(status) result(s)
    integer(c_int32_t), intent(in) :: status
    character(len=:), allocatable :: s
    s = from_c_string(c_status_string(status))
  end function gr_status_string

  !> GR_OK if the library provides the ABI of this module, else GR_ERR_ABI_MISMATCH.
  function gr_check_abi(message, expected) result(st)
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t), intent(in), optional :: expected
    integer(c_int32_t) :: st
    if (present(expected)) then
       st = c_check_abi(expected)
    else
       st = c_check_abi(GR_ABI_VERSION)
    end if
    if (present(message)) message = last_message()
  end function gr_check_abi

  ! ---- scene ------------------------------------------------------------------

  !> n disks at reduced density rho on a regular array (unit box, paper defaults).
  function gr_scene_new_lattice(scene, n, rho, message) result(st)
    type(gr_scene_t), intent(out) :: scene
    integer, intent(in) :: n
    real(c_double), intent(in) :: rho
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    if (n < 0) then
       st = c_scene_new_lattice(0_c_size_t, rho, scene%ptr)
    else
       st = c_scene_new_lattice(int(n, c_size_t), rho, scene%ptr)
    end if
    if (present(message)) message = last_message()
  end function gr_scene_new_lattice

  !> Host-given disks: positions x(2, n) and velocities v(2, n).
  function gr_scene_new_given(scene, x, v, message) result(st)
    type(gr_scene_t), intent(out) :: scene
    real(c_double), intent(in) :: x(:, :), v(:, :)
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    if (size(x, 1) /= 2 .or. size(v, 1) /= 2 .or. size(v, 2) /= size(x, 2)) then
       st = GR_ERR_INVALID_ARGUMENT
       if (present(message)) message = 'gr_scene_new_given: x and v must both have shape (2, n)'
       return
    end if
    st = c_scene_new_given(int(size(x, 2), c_size_t), x, v, scene%ptr)
    if (present(message)) message = last_message()
  end function gr_scene_new_given

  !> The current state of a simulation as a scene of given disks.
  function gr_scene_from_simulation(scene, sim, message) result(st)
    type(gr_scene_t), intent(out) :: scene
    type(gr_simulation_t), intent(in) :: sim
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    st = c_scene_from_simulation(sim%ptr, scene%ptr)
    if (present(message)) message = last_message()
  end function gr_scene_from_simulation

  !> Releases a scene (a released or never-created one is accepted).
  subroutine gr_scene_destroy(scene)
    type(gr_scene_t), intent(inout) :: scene
    integer(c_int32_t) :: st
    st = c_scene_destroy(scene%ptr)
    scene%ptr = c_null_ptr
  end subroutine gr_scene_destroy

  function gr_scene_set_box(scene, lx, ly, message) result(st)
    type(gr_scene_t), intent(in) :: scene
    real(c_double), intent(in) :: lx, ly
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    st = c_scene_set_box(scene%ptr, lx, ly)
    if (present(message)) message = last_message()
  end function gr_scene_set_box

  !> model: GR_LAW_ELASTIC, GR_LAW_CONTACT_VELOCITY (value r),
  !> GR_LAW_MOMENTUM_EXCHANGE (value r_M) or GR_LAW_VISCOELASTIC (value delta);
  !> GR_LAW_THRESHOLD has two parameters: gr_scene_set_restitution_law.
  function gr_scene_set_restitution(scene, model, value, message) result(st)
    type(gr_scene_t), intent(in) :: scene
    integer(c_int32_t), intent(in) :: model
    real(c_double), intent(in) :: value
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    st = c_scene_set_restitution(scene%ptr, model, value)
    if (present(message)) message = last_message()
  end function gr_scene_set_restitution

  !> A law with up to two parameters: GR_LAW_THRESHOLD with p1 = r (impacts at a
  !> normal speed v_n >= v0) and p2 = v0 (slower ones are elastic); any other model
  !> with p1 as its value (p2 unused).
  function gr_scene_set_restitution_law(scene, model, p1, p2, message) result(st)
    type(gr_scene_t), intent(in) :: scene
    integer(c_int32_t), intent(in) :: model
    real(c_double), intent(in) :: p1, p2
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    st = c_scene_set_restitution_law(scene%ptr, model, p1, p2)
    if (present(message)) message = last_message()
  end function gr_scene_set_restitution_law

  !> The coefficient of normal restitution eps that the law (model, p1, p2) gives an
  !> impact at normal relative speed v_n >= 0, bit for bit as the engine applies it.
  function gr_restitution_coefficient(model, p1, p2, v_n, epsilon, message) result(st)
    integer(c_int32_t), intent(in) :: model
    real(c_double), intent(in) :: p1, p2, v_n
    real(c_double), intent(out) :: epsilon
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    st = c_restitution_coefficient(model, p1, p2, v_n, epsilon)
    if (present(message)) message = last_message()
  end function gr_restitution_coefficient

  !> precision: GR_PRECISION_F32, GR_PRECISION_F64 (default) or GR_PRECISION_DOUBLE_DOUBLE.
  function gr_scene_set_precision(scene, precision, message) result(st)
    type(gr_scene_t), intent(in) :: scene
    integer(c_int32_t), intent(in) :: precision
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    st = c_scene_set_precision(scene%ptr, precision)
    if (present(message)) message = last_message()
  end function gr_scene_set_precision

  function gr_scene_set_tc(scene, tc, message) result(st)
    type(gr_scene_t), intent(in) :: scene
    real(c_double), intent(in) :: tc
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    st = c_scene_set_double(scene%ptr, tc)
    if (present(message)) message = last_message()
  end function gr_scene_set_tc

  function gr_scene_set_diameter(scene, sigma, message) result(st)
    type(gr_scene_t), intent(in) :: scene
    real(c_double), intent(in) :: sigma
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    st = c_scene_set_diameter(scene%ptr, sigma)
    if (present(message)) message = last_message()
  end function gr_scene_set_diameter

  function gr_scene_set_density(scene, rho, message) result(st)
    type(gr_scene_t), intent(in) :: scene
    real(c_double), intent(in) :: rho
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    st = c_scene_set_density(scene%ptr, rho)
    if (present(message)) message = last_message()
  end function gr_scene_set_density

  function gr_scene_set_mass(scene, mass, message) result(st)
    type(gr_scene_t), intent(in) :: scene
    real(c_double), intent(in) :: mass
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    st = c_scene_set_mass(scene%ptr, mass)
    if (present(message)) message = last_message()
  end function gr_scene_set_mass

  !> Per-disk diameters and/or masses (n each; an absent one keeps the common value).
  function gr_scene_set_per_disk(scene, diameters, masses, message) result(st)
    type(gr_scene_t), intent(in) :: scene
    real(c_double), intent(in), optional, target, contiguous :: diameters(:), masses(:)
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    type(c_ptr) :: d, m
    integer(c_size_t) :: n
    d = c_null_ptr
    m = c_null_ptr
    n = 0
    if (present(diameters)) then
       d = c_loc_double(diameters)
       n = size(diameters, kind=c_size_t)
    end if
    if (present(masses)) then
       m = c_loc_double(masses)
       if (present(diameters) .and. n /= size(masses, kind=c_size_t)) then
          st = GR_ERR_INVALID_ARGUMENT
          if (present(message)) message = 'gr_scene_set_per_disk: diameters and masses differ in size'
          return
       end if
       n = size(masses, kind=c_size_t)
    end if
    st = c_scene_set_per_disk(scene%ptr, d, m, n)
    if (present(message)) message = last_message()
  end function gr_scene_set_per_disk

  function c_loc_double(a) result(p)
    use, intrinsic :: iso_c_binding, only: c_loc
    real(c_double), intent(in), target, contiguous :: a(:)
    type(c_ptr) :: p
    if (size(a) == 0) then
       p = c_null_ptr
    else
       p = c_loc(a(1))
    end if
  end function c_loc_double

  function gr_scene_set_seed(scene, seed, message) result(st)
    type(gr_scene_t), intent(in) :: scene
    integer(c_int64_t), intent(in) :: seed
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    st = c_scene_set_seed(scene%ptr, seed)
    if (present(message)) message = last_message()
  end function gr_scene_set_seed

  function gr_scene_set_kt(scene, kt, message) result(st)
    type(gr_scene_t), intent(in) :: scene
    real(c_double), intent(in) :: kt
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    st = c_scene_set_kt(scene%ptr, kt)
    if (present(message)) message = last_message()
  end function gr_scene_set_kt

  !> Elastic thermalisation before time zero, in collisions per particle.
  function gr_scene_set_thermalise(scene, per_particle, message) result(st)
    type(gr_scene_t), intent(in) :: scene
    real(c_double), intent(in) :: per_particle
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    st = c_scene_set_thermalise(scene%ptr, per_particle)
    if (present(message)) message = last_message()
  end function gr_scene_set_thermalise

  !> GR_ARRAY_SQUARE or GR_ARRAY_TRIANGULAR.
  function gr_scene_set_arrangement(scene, arrangement, message) result(st)
    type(gr_scene_t), intent(in) :: scene
    integer(c_int32_t), intent(in) :: arrangement
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    st = c_scene_set_arrangement(scene%ptr, arrangement)
    if (present(message)) message = last_message()
  end function gr_scene_set_arrangement

  function gr_scene_set_engine_options(scene, cell_factor, max_cells_per_disk, collapse_rel, &
       collapse_limit, message) result(st)
    type(gr_scene_t), intent(in) :: scene
    real(c_double), intent(in) :: cell_factor, max_cells_per_disk, collapse_rel
    integer, intent(in) :: collapse_limit
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    st = c_scene_set_engine_options(scene%ptr, cell_factor, max_cells_per_disk, collapse_rel, &
         int(collapse_limit, c_int32_t))
    if (present(message)) message = last_message()
  end function gr_scene_set_engine_options

  ! ---- simulation -------------------------------------------------------------

  !> Builds and thermalises a scene.
  function gr_simulation_new(sim, scene, message) result(st)
    type(gr_simulation_t), intent(out) :: sim
    type(gr_scene_t), intent(in) :: scene
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    st = c_simulation_new(scene%ptr, sim%ptr)
    if (present(message)) message = last_message()
  end function gr_simulation_new

  function gr_simulation_clone(copy, sim, message) result(st)
    type(gr_simulation_t), intent(out) :: copy
    type(gr_simulation_t), intent(in) :: sim
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    st = c_simulation_clone(sim%ptr, copy%ptr)
    if (present(message)) message = last_message()
  end function gr_simulation_clone

  !> Releases a simulation (a released or never-created one is accepted).
  subroutine gr_simulation_destroy(sim)
    type(gr_simulation_t), intent(inout) :: sim
    integer(c_int32_t) :: st
    st = c_simulation_destroy(sim%ptr)
    sim%ptr = c_null_ptr
  end subroutine gr_simulation_destroy

  !> One event: kind (GR_EVENT_*), disks a and b (1-based; 0 = none).
  function gr_step(sim, kind, a, b, message) result(st)
    type(gr_simulation_t), intent(in) :: sim
    integer(c_int32_t), intent(out) :: kind
    integer(c_int64_t), intent(out) :: a, b
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    integer(c_size_t) :: ca, cb
    st = c_step(sim%ptr, kind, ca, cb)
    a = disk_index(ca)
    b = disk_index(cb)
    if (present(message)) message = last_message()
  end function gr_step

  elemental function disk_index(c) result(i)
    integer(c_size_t), intent(in) :: c
    integer(c_int64_t) :: i
    if (c == -1_c_size_t) then
       i = 0
    else
       i = int(c, c_int64_t) + 1
    end if
  end function disk_index

  !> Every event up to absolute time t; at most max_events events if given.
  function gr_advance_to(sim, t, max_events, message) result(st)
    type(gr_simulation_t), intent(in) :: sim
    real(c_double), intent(in) :: t
    integer(c_int64_t), intent(in), optional :: max_events
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    if (present(max_events)) then
       st = c_advance_to_bounded(sim%ptr, t, max_events)
    else
       st = c_advance_to_bounded(sim%ptr, t, GR_UNLIMITED)
    end if
    if (present(message)) message = last_message()
  end function gr_advance_to

  !> Exactly n more collisions; at most max_events events if given.
  function gr_advance_collisions(sim, n, max_events, message) result(st)
    type(gr_simulation_t), intent(in) :: sim
    integer(c_int64_t), intent(in) :: n
    integer(c_int64_t), intent(in), optional :: max_events
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    if (present(max_events)) then
       st = c_advance_collisions_bounded(sim%ptr, n, max_events)
    else
       st = c_advance_collisions_bounded(sim%ptr, n, GR_UNLIMITED)
    end if
    if (present(message)) message = last_message()
  end function gr_advance_collisions

  function gr_set_restitution(sim, model, value, tc, message) result(st)
    type(gr_simulation_t), intent(in) :: sim
    integer(c_int32_t), intent(in) :: model
    real(c_double), intent(in) :: value, tc
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    st = c_set_restitution(sim%ptr, model, value, tc)
    if (present(message)) message = last_message()
  end function gr_set_restitution

  !> The collision law from now on; the TC duration stays as it is.
  function gr_simulation_set_restitution(sim, model, value, message) result(st)
    type(gr_simulation_t), intent(in) :: sim
    integer(c_int32_t), intent(in) :: model
    real(c_double), intent(in) :: value
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    st = c_simulation_set_restitution(sim%ptr, model, value)
    if (present(message)) message = last_message()
  end function gr_simulation_set_restitution

  !> The collision law from now on with up to two parameters (as
  !> gr_scene_set_restitution_law); the TC duration stays as it is.
  function gr_simulation_set_restitution_law(sim, model, p1, p2, message) result(st)
    type(gr_simulation_t), intent(in) :: sim
    integer(c_int32_t), intent(in) :: model
    real(c_double), intent(in) :: p1, p2
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    st = c_simulation_set_restitution_law(sim%ptr, model, p1, p2)
    if (present(message)) message = last_message()
  end function gr_simulation_set_restitution_law

  !> The collision law in force: its GR_LAW_* model, its parameters as
  !> gr_simulation_set_restitution_law takes them, and the TC duration.
  function gr_restitution_law(sim, model, p1, p2, tc, message) result(st)
    type(gr_simulation_t), intent(in) :: sim
    integer(c_int32_t), intent(out) :: model
    real(c_double), intent(out) :: p1, p2, tc
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    st = c_restitution_law(sim%ptr, model, p1, p2, tc)
    if (present(message)) message = last_message()
  end function gr_restitution_law

  !> The TC duration from now on (0 = off); the collision law stays as it is.
  function gr_simulation_set_tc(sim, tc, message) result(st)
    type(gr_simulation_t), intent(in) :: sim
    real(c_double), intent(in) :: tc
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    st = c_simulation_set_tc(sim%ptr, tc)
    if (present(message)) message = last_message()
  end function gr_simulation_set_tc

  !> The collapse reported by the last advance call (detected = .false. if none).
  function gr_collapse_info(sim, detected, time, a, b, burst, stall_dt, message) result(st)
    type(gr_simulation_t), intent(in) :: sim
    logical, intent(out) :: detected
    real(c_double), intent(out) :: time, stall_dt
    integer(c_int64_t), intent(out) :: a, b
    integer(c_int32_t), intent(out) :: burst
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st, d
    integer(c_size_t) :: ca, cb
    st = c_collapse_info(sim%ptr, d, time, ca, cb, burst, stall_dt)
    detected = d /= 0
    a = disk_index(ca)
    b = disk_index(cb)
    if (present(message)) message = last_message()
  end function gr_collapse_info

  ! ---- getters ----------------------------------------------------------------

  !> The state's precision as GR_PRECISION_* in p.
  function gr_precision(sim, p, message) result(st)
    type(gr_simulation_t), intent(in) :: sim
    integer(c_int32_t), intent(out) :: p
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    p = 0
    st = c_precision(sim%ptr, p)
    if (present(message)) message = last_message()
  end function gr_precision

  function gr_n(sim, n, message) result(st)
    type(gr_simulation_t), intent(in) :: sim
    integer, intent(out) :: n
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    integer(c_size_t) :: cn
    cn = 0
    st = c_n(sim%ptr, cn)
    n = int(cn)
    if (present(message)) message = last_message()
  end function gr_n

  function gr_time(sim, t, message) result(st)
    type(gr_simulation_t), intent(in) :: sim
    real(c_double), intent(out) :: t
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    st = c_time(sim%ptr, t)
    if (present(message)) message = last_message()
  end function gr_time

  function gr_collisions(sim, n, message) result(st)
    type(gr_simulation_t), intent(in) :: sim
    integer(c_int64_t), intent(out) :: n
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    st = c_collisions(sim%ptr, n)
    if (present(message)) message = last_message()
  end function gr_collisions

  function gr_kinetic_energy(sim, e, message) result(st)
    type(gr_simulation_t), intent(in) :: sim
    real(c_double), intent(out) :: e
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    st = c_kinetic_energy(sim%ptr, e)
    if (present(message)) message = last_message()
  end function gr_kinetic_energy

  function gr_initial_energy(sim, e, message) result(st)
    type(gr_simulation_t), intent(in) :: sim
    real(c_double), intent(out) :: e
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    st = c_initial_energy(sim%ptr, e)
    if (present(message)) message = last_message()
  end function gr_initial_energy

  function gr_collision_virial(sim, w, message) result(st)
    type(gr_simulation_t), intent(in) :: sim
    real(c_double), intent(out) :: w
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    st = c_collision_virial(sim%ptr, w)
    if (present(message)) message = last_message()
  end function gr_collision_virial

  !> 64 bits as 16 lower-case hexadecimal digits, as the C and C++ hosts print them
  !> (`%016llx`), so that every host's output diffs against every other's; Fortran's
  !> own Z edit descriptor writes upper case.
  function gr_hex(bits) result(text)
    integer(c_int64_t), intent(in) :: bits
    character(len=16) :: text
    integer :: k
    write (text, '(z16.16)') bits
    do k = 1, 16
      if (text(k:k) >= 'A' .and. text(k:k) <= 'F') text(k:k) = achar(iachar(text(k:k)) + 32)
    end do
  end function gr_hex

  !> The 64-bit state hash (as a signed integer with the same bits; print it with
  !> gr_hex, as the other hosts do).
  function gr_state_hash(sim, hash, message) result(st)
    type(gr_simulation_t), intent(in) :: sim
    integer(c_int64_t), intent(out) :: hash
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    st = c_state_hash(sim%ptr, hash)
    if (present(message)) message = last_message()
  end function gr_state_hash

  function gr_counters(sim, collisions, crossings, invalidated, rebases, message) result(st)
    type(gr_simulation_t), intent(in) :: sim
    integer(c_int64_t), intent(out) :: collisions, crossings, invalidated, rebases
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    st = c_counters(sim%ptr, collisions, crossings, invalidated, rebases)
    if (present(message)) message = last_message()
  end function gr_counters

  function gr_momentum(sim, p, message) result(st)
    type(gr_simulation_t), intent(in) :: sim
    real(c_double), intent(out) :: p(2)
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    st = c_momentum(sim%ptr, p(1), p(2))
    if (present(message)) message = last_message()
  end function gr_momentum

  function gr_box_size(sim, l, message) result(st)
    type(gr_simulation_t), intent(in) :: sim
    real(c_double), intent(out) :: l(2)
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    st = c_box_size(sim%ptr, l(1), l(2))
    if (present(message)) message = last_message()
  end function gr_box_size

  !> Positions into x(2, n) (n = N; a smaller x gives GR_ERR_BUFFER_TOO_SMALL).
  function gr_positions(sim, x, message) result(st)
    type(gr_simulation_t), intent(in) :: sim
    real(c_double), intent(out), contiguous :: x(:, :)
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    integer(c_size_t) :: written
    st = c_positions(sim%ptr, x, size(x, kind=c_size_t), written)
    if (present(message)) message = last_message()
  end function gr_positions

  !> Velocities into v(2, n).
  function gr_velocities(sim, v, message) result(st)
    type(gr_simulation_t), intent(in) :: sim
    real(c_double), intent(out), contiguous :: v(:, :)
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    integer(c_size_t) :: written
    st = c_velocities(sim%ptr, v, size(v, kind=c_size_t), written)
    if (present(message)) message = last_message()
  end function gr_velocities

  !> Diameters into d(n).
  function gr_diameters(sim, d, message) result(st)
    type(gr_simulation_t), intent(in) :: sim
    real(c_double), intent(out), contiguous :: d(:)
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    integer(c_size_t) :: written
    st = c_diameters(sim%ptr, d, size(d, kind=c_size_t), written)
    if (present(message)) message = last_message()
  end function gr_diameters

  !> Masses into m(n).
  function gr_masses(sim, m, message) result(st)
    type(gr_simulation_t), intent(in) :: sim
    real(c_double), intent(out), contiguous :: m(:)
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    integer(c_size_t) :: written
    st = c_masses(sim%ptr, m, size(m, kind=c_size_t), written)
    if (present(message)) message = last_message()
  end function gr_masses

  ! ---- checkpoint ---------------------------------------------------------------

  !> The whole state as checkpoint bytes, allocated to their size.
  function gr_checkpoint(sim, bytes, message) result(st)
    type(gr_simulation_t), intent(in) :: sim
    integer(c_int8_t), allocatable, intent(out) :: bytes(:)
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    integer(c_size_t) :: nbytes, written
    nbytes = 0
    written = 0
    st = c_checkpoint_size(sim%ptr, c_null_ptr, 0_c_size_t, nbytes)
    if (st == GR_OK) then
       allocate (bytes(nbytes))
       st = c_checkpoint(sim%ptr, bytes, nbytes, written)
    else
       allocate (bytes(0))
    end if
    if (present(message)) message = last_message()
  end function gr_checkpoint

  !> A simulation rebuilt from checkpoint bytes.
  function gr_restore(sim, bytes, message) result(st)
    type(gr_simulation_t), intent(out) :: sim
    integer(c_int8_t), intent(in) :: bytes(:)
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    st = c_restore(bytes, size(bytes, kind=c_size_t), sim%ptr)
    if (present(message)) message = last_message()
  end function gr_restore

  !> Streams the checkpoint to the file `path`, with no copy in memory.
  function gr_checkpoint_to_file(sim, path, message) result(st)
    type(gr_simulation_t), intent(in) :: sim
    character(len=*), intent(in) :: path
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    st = c_checkpoint_to_file(sim%ptr, trim(path) // c_null_char)
    if (present(message)) message = last_message()
  end function gr_checkpoint_to_file

  !> A simulation restored from the checkpoint file `path`, streamed.
  function gr_restore_from_file(sim, path, message) result(st)
    type(gr_simulation_t), intent(out) :: sim
    character(len=*), intent(in) :: path
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    st = c_restore_from_file(trim(path) // c_null_char, sim%ptr)
    if (present(message)) message = last_message()
  end function gr_restore_from_file

  ! ---- observables --------------------------------------------------------------
  ! Configurations from host arrays: x(2, n) centres inside [0, lx) x [0, ly), and
  ! either d(n) per-disk diameters or one `diameter` for all. Outputs of unknown
  ! length are allocatable arrays (allocated here with the size query).

  !> The C address of a host position array (NULL for an empty one).
  function positions_ptr(x) result(p)
    real(c_double), intent(in), target, contiguous :: x(:, :)
    type(c_ptr) :: p
    p = c_null_ptr
    if (size(x) > 0) p = c_loc(x)
  end function positions_ptr

  !> The C address of optional per-disk diameters (NULL when absent).
  function diameters_ptr(d) result(p)
    real(c_double), intent(in), target, contiguous, optional :: d(:)
    type(c_ptr) :: p
    p = c_null_ptr
    if (present(d)) then
       if (size(d) > 0) p = c_loc(d)
    end if
  end function diameters_ptr

  !> The clusters of the simulation's configuration for bond gap `gap`
  !> (GR_DEFAULT_GAP = 0.1 is the paper's; the cutoff is strict).
  function gr_clusters_new(clusters, sim, gap, message) result(st)
    type(gr_clusters_t), intent(out) :: clusters
    type(gr_simulation_t), intent(in) :: sim
    real(c_double), intent(in) :: gap
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    st = c_clusters_new(sim%ptr, gap, clusters%ptr)
    if (present(message)) message = last_message()
  end function gr_clusters_new

  !> The clusters of host arrays x(2, n), box lx x ly, diameters d(n) or `diameter`.
  function gr_clusters_new_arrays(clusters, x, lx, ly, diameter, gap, d, message) result(st)
    type(gr_clusters_t), intent(out) :: clusters
    real(c_double), intent(in), target, contiguous :: x(:, :)
    real(c_double), intent(in) :: lx, ly, diameter, gap
    real(c_double), intent(in), target, contiguous, optional :: d(:)
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    st = c_clusters_new_arrays(positions_ptr(x), size(x, 2, kind=c_size_t), lx, ly, &
         diameters_ptr(d), diameter, gap, clusters%ptr)
    if (present(message)) message = last_message()
  end function gr_clusters_new_arrays

  !> Releases a clusters handle (a null one is accepted).
  subroutine gr_clusters_destroy(clusters)
    type(gr_clusters_t), intent(inout) :: clusters
    integer(c_int32_t) :: st
    st = c_clusters_destroy(clusters%ptr)
    clusters%ptr = c_null_ptr
  end subroutine gr_clusters_destroy

  !> n_c, the largest cluster and its wrapping, bonds, percolation.
  function gr_clusters_summary(clusters, summary, message) result(st)
    type(gr_clusters_t), intent(in) :: clusters
    type(gr_cluster_summary_t), intent(out) :: summary
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    st = c_clusters_summary(clusters%ptr, summary)
    if (present(message)) message = last_message()
  end function gr_clusters_summary

  !> The moments m(k) = M_k for k = 1..size(m) (the paper's Eq. 1).
  function gr_clusters_moments(clusters, m, message) result(st)
    type(gr_clusters_t), intent(in) :: clusters
    real(c_double), intent(out), contiguous :: m(:)
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    integer(c_size_t) :: written
    st = c_clusters_moments(clusters%ptr, int(size(m), c_int32_t), m, size(m, kind=c_size_t), &
         written)
    if (present(message)) message = last_message()
  end function gr_clusters_moments

  !> The size distribution: nd(i + 1) = n_i, the number of clusters of size i,
  !> i = 0..largest (allocated here).
  function gr_clusters_size_distribution(clusters, nd, message) result(st)
    type(gr_clusters_t), intent(in) :: clusters
    integer(c_int64_t), allocatable, target, intent(out) :: nd(:)
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    integer(c_size_t) :: n, written
    st = c_clusters_size_distribution(clusters%ptr, c_null_ptr, 0_c_size_t, n)
    if (st == GR_OK) then
       allocate (nd(n))
       if (n > 0) st = c_clusters_size_distribution(clusters%ptr, c_loc(nd), n, written)
    end if
    if (present(message)) message = last_message()
  end function gr_clusters_size_distribution

  !> The cluster label of every disk (0-based labels, as in C; allocated here).
  function gr_clusters_labels(clusters, labels, message) result(st)
    type(gr_clusters_t), intent(in) :: clusters
    integer(c_int32_t), allocatable, target, intent(out) :: labels(:)
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    integer(c_size_t) :: n, written
    st = c_clusters_labels(clusters%ptr, c_null_ptr, 0_c_size_t, n)
    if (st == GR_OK) then
       allocate (labels(n))
       if (n > 0) st = c_clusters_labels(clusters%ptr, c_loc(labels), n, written)
    end if
    if (present(message)) message = last_message()
  end function gr_clusters_labels

  !> The histogram of neighbourhood counts within R = alpha*sigma: hist(k + 1) is
  !> the number of disks whose box holds k disks (allocated here). `central` is
  !> GR_CENTRAL_DISK_COUNTED (the paper's) or GR_CENTRAL_DISK_NOT_COUNTED.
  function gr_observe_neighbourhood_histogram(sim, alpha, central, hist, message) result(st)
    type(gr_simulation_t), intent(in) :: sim
    real(c_double), intent(in) :: alpha
    integer(c_int32_t), intent(in) :: central
    integer(c_int64_t), allocatable, target, intent(out) :: hist(:)
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    integer(c_size_t) :: n, written
    st = c_neighbourhood_histogram(sim%ptr, alpha, central, c_null_ptr, 0_c_size_t, n)
    if (st == GR_OK) then
       allocate (hist(n))
       if (n > 0) st = c_neighbourhood_histogram(sim%ptr, alpha, central, c_loc(hist), n, &
            written)
    end if
    if (present(message)) message = last_message()
  end function gr_observe_neighbourhood_histogram

  !> The neighbourhood count of every disk, counts(n) (caller-sized: n disks).
  function gr_observe_neighbourhood_counts(sim, alpha, central, counts, message) result(st)
    type(gr_simulation_t), intent(in) :: sim
    real(c_double), intent(in) :: alpha
    integer(c_int32_t), intent(in) :: central
    integer(c_int64_t), intent(out), target, contiguous :: counts(:)
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    integer(c_size_t) :: n
    type(c_ptr) :: p
    p = c_null_ptr
    if (size(counts) > 0) p = c_loc(counts)
    st = c_neighbourhood_counts(sim%ptr, alpha, central, p, size(counts, kind=c_size_t), n)
    if (present(message)) message = last_message()
  end function gr_observe_neighbourhood_counts

  !> The neighbourhood histogram of host arrays (allocated here).
  function gr_observe_neighbourhood_histogram_arrays(x, lx, ly, diameter, alpha, central, &
       hist, d, message) result(st)
    real(c_double), intent(in), target, contiguous :: x(:, :)
    real(c_double), intent(in) :: lx, ly, diameter, alpha
    integer(c_int32_t), intent(in) :: central
    integer(c_int64_t), allocatable, target, intent(out) :: hist(:)
    real(c_double), intent(in), target, contiguous, optional :: d(:)
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    integer(c_size_t) :: n, nd, written
    nd = size(x, 2, kind=c_size_t)
    st = c_neighbourhood_histogram_arrays(positions_ptr(x), nd, lx, ly, diameters_ptr(d), &
         diameter, alpha, central, c_null_ptr, 0_c_size_t, n)
    if (st == GR_OK) then
       allocate (hist(n))
       if (n > 0) st = c_neighbourhood_histogram_arrays(positions_ptr(x), nd, lx, ly, &
            diameters_ptr(d), diameter, alpha, central, c_loc(hist), n, written)
    end if
    if (present(message)) message = last_message()
  end function gr_observe_neighbourhood_histogram_arrays

  !> Exact anti-percolation p(i) = P(sigma_b(i)); p must have size(sigma_b) entries.
  function gr_observe_anti_percolation(sim, sigma_b, p, message) result(st)
    type(gr_simulation_t), intent(in) :: sim
    real(c_double), intent(in), contiguous :: sigma_b(:)
    real(c_double), intent(out), contiguous :: p(:)
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    if (size(p) /= size(sigma_b)) then
       st = GR_ERR_INVALID_ARGUMENT
       if (present(message)) message = 'p and sigma_b must have the same size'
       return
    end if
    st = c_anti_percolation(sim%ptr, sigma_b, size(sigma_b, kind=c_size_t), p)
    if (present(message)) message = last_message()
  end function gr_observe_anti_percolation

  !> Exact anti-percolation of host arrays.
  function gr_observe_anti_percolation_arrays(x, lx, ly, diameter, sigma_b, p, d, message) &
       result(st)
    real(c_double), intent(in), target, contiguous :: x(:, :)
    real(c_double), intent(in) :: lx, ly, diameter
    real(c_double), intent(in), contiguous :: sigma_b(:)
    real(c_double), intent(out), contiguous :: p(:)
    real(c_double), intent(in), target, contiguous, optional :: d(:)
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    if (size(p) /= size(sigma_b)) then
       st = GR_ERR_INVALID_ARGUMENT
       if (present(message)) message = 'p and sigma_b must have the same size'
       return
    end if
    st = c_anti_percolation_arrays(positions_ptr(x), size(x, 2, kind=c_size_t), lx, ly, &
         diameters_ptr(d), diameter, sigma_b, size(sigma_b, kind=c_size_t), p)
    if (present(message)) message = last_message()
  end function gr_observe_anti_percolation_arrays

  !> The paper's Monte Carlo P(sigma_B): p and its standard error se, one per
  !> bullet size, from `bullets` points of the seeded stream `seed`.
  function gr_observe_anti_percolation_mc(sim, sigma_b, bullets, seed, p, se, message) &
       result(st)
    type(gr_simulation_t), intent(in) :: sim
    real(c_double), intent(in), contiguous :: sigma_b(:)
    integer(c_int64_t), intent(in) :: bullets, seed
    real(c_double), intent(out), contiguous :: p(:), se(:)
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    if (size(p) /= size(sigma_b) .or. size(se) /= size(sigma_b)) then
       st = GR_ERR_INVALID_ARGUMENT
       if (present(message)) message = 'p, se and sigma_b must have the same size'
       return
    end if
    st = c_anti_percolation_mc(sim%ptr, sigma_b, size(sigma_b, kind=c_size_t), bullets, &
         seed, p, se)
    if (present(message)) message = last_message()
  end function gr_observe_anti_percolation_mc

  !> g(r) over size(g) equal bins of [r_min, r_max).
  function gr_observe_radial_distribution(sim, r_min, r_max, g, message) result(st)
    type(gr_simulation_t), intent(in) :: sim
    real(c_double), intent(in) :: r_min, r_max
    real(c_double), intent(out), contiguous :: g(:)
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    integer(c_size_t) :: written
    st = c_radial_distribution(sim%ptr, r_min, r_max, size(g, kind=c_size_t), g, &
         size(g, kind=c_size_t), written)
    if (present(message)) message = last_message()
  end function gr_observe_radial_distribution

  !> g(r) of host arrays over size(g) bins.
  function gr_observe_radial_distribution_arrays(x, lx, ly, diameter, r_min, r_max, g, d, &
       message) result(st)
    real(c_double), intent(in), target, contiguous :: x(:, :)
    real(c_double), intent(in) :: lx, ly, diameter, r_min, r_max
    real(c_double), intent(out), contiguous :: g(:)
    real(c_double), intent(in), target, contiguous, optional :: d(:)
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    integer(c_size_t) :: written
    st = c_radial_distribution_arrays(positions_ptr(x), size(x, 2, kind=c_size_t), lx, ly, &
         diameters_ptr(d), diameter, r_min, r_max, size(g, kind=c_size_t), g, &
         size(g, kind=c_size_t), written)
    if (present(message)) message = last_message()
  end function gr_observe_radial_distribution_arrays

  !> S(k) for 0 < |k| <= k_max: sk(:, j) = (kx, ky, |k|, S) (allocated here).
  function gr_observe_structure_factor(sim, k_max, sk, message) result(st)
    type(gr_simulation_t), intent(in) :: sim
    real(c_double), intent(in) :: k_max
    real(c_double), allocatable, target, intent(out) :: sk(:, :)
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    integer(c_size_t) :: n, written
    st = c_structure_factor(sim%ptr, k_max, c_null_ptr, 0_c_size_t, n)
    if (st == GR_OK) then
       allocate (sk(4, n / 4))
       if (n > 0) st = c_structure_factor(sim%ptr, k_max, c_loc(sk), n, written)
    end if
    if (present(message)) message = last_message()
  end function gr_observe_structure_factor

  !> The fourth cumulant a2 of the peculiar velocities.
  function gr_observe_a2(sim, a2, message) result(st)
    type(gr_simulation_t), intent(in) :: sim
    real(c_double), intent(out) :: a2
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    st = c_observe_a2(sim%ptr, a2)
    if (present(message)) message = last_message()
  end function gr_observe_a2

  !> The granular temperature kT (centre-of-mass frame).
  function gr_observe_temperature(sim, kt, message) result(st)
    type(gr_simulation_t), intent(in) :: sim
    real(c_double), intent(out) :: kt
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    st = c_observe_temperature(sim%ptr, kt)
    if (present(message)) message = last_message()
  end function gr_observe_temperature

  !> Collisions per particle 2 N_col / N.
  function gr_observe_collisions_per_particle(sim, tc, message) result(st)
    type(gr_simulation_t), intent(in) :: sim
    real(c_double), intent(out) :: tc
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    st = c_observe_collisions_per_particle(sim%ptr, tc)
    if (present(message)) message = last_message()
  end function gr_observe_collisions_per_particle

  !> The paper's tau; convention GR_TAU_INITIAL_ENERGY or GR_TAU_CURRENT_ENERGY.
  function gr_observe_tau(sim, convention, tau, message) result(st)
    type(gr_simulation_t), intent(in) :: sim
    integer(c_int32_t), intent(in) :: convention
    real(c_double), intent(out) :: tau
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    st = c_observe_tau(sim%ptr, convention, tau)
    if (present(message)) message = last_message()
  end function gr_observe_tau

  !> The simulation's scalar state now (one end of a pressure window).
  function gr_observe_sample(sim, sample, message) result(st)
    type(gr_simulation_t), intent(in) :: sim
    type(gr_sample_t), intent(out) :: sample
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    st = c_observe_sample(sim%ptr, sample)
    if (present(message)) message = last_message()
  end function gr_observe_sample

  !> The virial pressure P, the kT used and Z = PA/(NkT) over the window a -> b.
  function gr_observe_virial_pressure(a, b, pressure, kt, z, message) result(st)
    type(gr_sample_t), intent(in) :: a, b
    real(c_double), intent(out) :: pressure, kt, z
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    st = c_observe_virial_pressure(a, b, pressure, kt, z)
    if (present(message)) message = last_message()
  end function gr_observe_virial_pressure

  ! ---- walls, gravity and driving ----

  !> Bounds an axis (GR_AXIS_X, GR_AXIS_Y) by walls: kinds GR_WALL_HARD (value: the
  !> restitution) or GR_WALL_THERMAL (value: kT); GR_WALL_NONE at both ends: periodic.
  function gr_scene_set_walls(scene, axis, lower_kind, lower_value, upper_kind, upper_value, &
       message) result(st)
    type(gr_scene_t), intent(in) :: scene
    integer(c_int32_t), intent(in) :: axis, lower_kind, upper_kind
    real(c_double), intent(in) :: lower_value, upper_value
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    st = c_scene_set_walls(scene%ptr, axis, lower_kind, lower_value, upper_kind, upper_value)
    if (present(message)) message = last_message()
  end function gr_scene_set_walls

  !> Makes the thermal walls of an axis slide along themselves at these speeds
  !> (plane Couette flow); after gr_scene_set_walls, which makes them stationary.
  function gr_scene_set_wall_speeds(scene, axis, lower_speed, upper_speed, message) result(st)
    type(gr_scene_t), intent(in) :: scene
    integer(c_int32_t), intent(in) :: axis
    real(c_double), intent(in) :: lower_speed, upper_speed
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    st = c_scene_set_wall_speeds(scene%ptr, axis, lower_speed, upper_speed)
    if (present(message)) message = last_message()
  end function gr_scene_set_wall_speeds

  !> Makes the hard walls of an axis vibrate along their normal, each displaced into
  !> the box by A (1 - cos(omega t)) (amplitude 0: still); after gr_scene_set_walls,
  !> which makes them still again. Their work is in gr_energy_injected.
  function gr_scene_set_wall_vibration(scene, axis, lower_amplitude, lower_frequency, &
       upper_amplitude, upper_frequency, message) result(st)
    type(gr_scene_t), intent(in) :: scene
    integer(c_int32_t), intent(in) :: axis
    real(c_double), intent(in) :: lower_amplitude, lower_frequency
    real(c_double), intent(in) :: upper_amplitude, upper_frequency
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    st = c_scene_set_wall_vibration(scene%ptr, axis, lower_amplitude, lower_frequency, &
         upper_amplitude, upper_frequency)
    if (present(message)) message = last_message()
  end function gr_scene_set_wall_vibration

  function gr_scene_set_gravity(scene, gx, gy, message) result(st)
    type(gr_scene_t), intent(in) :: scene
    real(c_double), intent(in) :: gx, gy
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    st = c_scene_set_gravity(scene%ptr, gx, gy)
    if (present(message)) message = last_message()
  end function gr_scene_set_gravity

  function gr_scene_set_thermostat(scene, rate, strength, message) result(st)
    type(gr_scene_t), intent(in) :: scene
    real(c_double), intent(in) :: rate, strength
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    st = c_scene_set_thermostat(scene%ptr, rate, strength)
    if (present(message)) message = last_message()
  end function gr_scene_set_thermostat

  function gr_scene_set_drive_seed(scene, seed, message) result(st)
    type(gr_scene_t), intent(in) :: scene
    integer(c_int64_t), intent(in) :: seed
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    st = c_scene_set_drive_seed(scene%ptr, seed)
    if (present(message)) message = last_message()
  end function gr_scene_set_drive_seed

  !> Lees-Edwards shear at rate gamma-dot (0: none); both axes periodic.
  function gr_scene_set_shear_rate(scene, rate, message) result(st)
    type(gr_scene_t), intent(in) :: scene
    real(c_double), intent(in) :: rate
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    st = c_scene_set_shear_rate(scene%ptr, rate)
    if (present(message)) message = last_message()
  end function gr_scene_set_shear_rate

  !> Rough disks: tangential restitution beta in [-1, 1] (-1 smooth) and inertia factor q.
  function gr_scene_set_roughness(scene, beta, q, message) result(st)
    type(gr_scene_t), intent(in) :: scene
    real(c_double), intent(in) :: beta, q
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    st = c_scene_set_roughness(scene%ptr, beta, q)
    if (present(message)) message = last_message()
  end function gr_scene_set_roughness

  !> Angular velocities w(n) of a given state's rough disks.
  function gr_scene_set_spins(scene, w, message) result(st)
    type(gr_scene_t), intent(in) :: scene
    real(c_double), intent(in), contiguous :: w(:)
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    st = c_scene_set_spins(scene%ptr, w, size(w, kind=c_size_t))
    if (present(message)) message = last_message()
  end function gr_scene_set_spins

  !> Angular velocities of rough disks into w(n).
  function gr_spins(sim, w, message) result(st)
    type(gr_simulation_t), intent(in) :: sim
    real(c_double), intent(out), contiguous :: w(:)
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    integer(c_size_t) :: written
    st = c_spins(sim%ptr, w, size(w, kind=c_size_t), written)
    if (present(message)) message = last_message()
  end function gr_spins

  function gr_rotational_energy(sim, e, message) result(st)
    type(gr_simulation_t), intent(in) :: sim
    real(c_double), intent(out) :: e
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    st = c_rotational_energy(sim%ptr, e)
    if (present(message)) message = last_message()
  end function gr_rotational_energy

  !> Total angular momentum about the origin (orbital, centres in the box, plus spins).
  function gr_angular_momentum(sim, l, message) result(st)
    type(gr_simulation_t), intent(in) :: sim
    real(c_double), intent(out) :: l
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    st = c_angular_momentum(sim%ptr, l)
    if (present(message)) message = last_message()
  end function gr_angular_momentum

  !> The collision stress (xx, xy, yy) since time zero and the Lees-Edwards offset.
  function gr_collision_stress(sim, stress, offset, message) result(st)
    type(gr_simulation_t), intent(in) :: sim
    real(c_double), intent(out) :: stress(3), offset
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    st = c_collision_stress(sim%ptr, stress, offset)
    if (present(message)) message = last_message()
  end function gr_collision_stress

  !> Normal momentum given to each wall since time zero: x lower, x upper, y lower, y upper.
  function gr_wall_impulse(sim, impulse, message) result(st)
    type(gr_simulation_t), intent(in) :: sim
    real(c_double), intent(out) :: impulse(4)
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    st = c_wall_impulse(sim%ptr, impulse)
    if (present(message)) message = last_message()
  end function gr_wall_impulse

  function gr_potential_energy(sim, e, message) result(st)
    type(gr_simulation_t), intent(in) :: sim
    real(c_double), intent(out) :: e
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    st = c_potential_energy(sim%ptr, e)
    if (present(message)) message = last_message()
  end function gr_potential_energy

  function gr_energy_injected(sim, e, message) result(st)
    type(gr_simulation_t), intent(in) :: sim
    real(c_double), intent(out) :: e
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    st = c_energy_injected(sim%ptr, e)
    if (present(message)) message = last_message()
  end function gr_energy_injected

  function gr_wall_and_kick_counts(sim, walls, kicks, message) result(st)
    type(gr_simulation_t), intent(in) :: sim
    integer(c_int64_t), intent(out) :: walls, kicks
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    st = c_wall_and_kick_counts(sim%ptr, walls, kicks)
    if (present(message)) message = last_message()
  end function gr_wall_and_kick_counts

  !> Energy each thermal wall has given the gas since time zero: x lower, x upper,
  !> y lower, y upper.
  function gr_wall_heat(sim, heat, message) result(st)
    type(gr_simulation_t), intent(in) :: sim
    real(c_double), intent(out) :: heat(4)
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    st = c_wall_heat(sim%ptr, heat)
    if (present(message)) message = last_message()
  end function gr_wall_heat

  !> Tangential momentum the disks gave each wall since time zero (zeros unless a
  !> wall slides): x lower, x upper, y lower, y upper.
  function gr_wall_traction(sim, traction, message) result(st)
    type(gr_simulation_t), intent(in) :: sim
    real(c_double), intent(out) :: traction(4)
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    st = c_wall_traction(sim%ptr, traction)
    if (present(message)) message = last_message()
  end function gr_wall_traction

  !> Lees–Edwards window events processed since time zero.
  function gr_shear_window_count(sim, windows, message) result(st)
    type(gr_simulation_t), intent(in) :: sim
    integer(c_int64_t), intent(out) :: windows
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    st = c_shear_window_count(sim%ptr, windows)
    if (present(message)) message = last_message()
  end function gr_shear_window_count
  ! ---- golden trajectories ---------------------------------------------------------

  !> Starts recording a copy of `sim` (from its present state) into the trace file
  !> `path`: detail GR_TRACE_HASHES, GR_TRACE_COLLISIONS or GR_TRACE_EVENTS, the
  !> trace hash every `hash_every` events and a checkpoint every
  !> `checkpoint_every` (0: never); `scene` describes the run in the header.
  function gr_trace_record_start(sim, path, detail, hash_every, checkpoint_every, scene, rec, &
       message) result(st)
    type(gr_simulation_t), intent(in) :: sim
    character(len=*), intent(in) :: path, scene
    integer(c_int32_t), intent(in) :: detail
    integer(c_int64_t), intent(in) :: hash_every, checkpoint_every
    type(gr_trace_recorder_t), intent(out) :: rec
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    st = c_trace_record_start(sim%ptr, trim(path) // c_null_char, detail, hash_every, &
         checkpoint_every, scene // c_null_char, rec%ptr)
    if (present(message)) message = last_message()
  end function gr_trace_record_start

  !> Processes and records events until n more collisions have happened.
  function gr_trace_record_advance_collisions(rec, n, message) result(st)
    type(gr_trace_recorder_t), intent(in) :: rec
    integer(c_int64_t), intent(in) :: n
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    st = c_trace_record_advance_collisions(rec%ptr, n)
    if (present(message)) message = last_message()
  end function gr_trace_record_advance_collisions

  !> Changes the collision law (GR_LAW_*, its value, t_c) and records the change.
  function gr_trace_record_set_restitution(rec, model, value, tc, message) result(st)
    type(gr_trace_recorder_t), intent(in) :: rec
    integer(c_int32_t), intent(in) :: model
    real(c_double), intent(in) :: value, tc
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    st = c_trace_record_set_restitution(rec%ptr, model, value, tc)
    if (present(message)) message = last_message()
  end function gr_trace_record_set_restitution

  !> As gr_trace_record_set_restitution with up to two parameters (the threshold law).
  function gr_trace_record_set_restitution_law(rec, model, p1, p2, tc, message) result(st)
    type(gr_trace_recorder_t), intent(in) :: rec
    integer(c_int32_t), intent(in) :: model
    real(c_double), intent(in) :: p1, p2, tc
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    st = c_trace_record_set_restitution_law(rec%ptr, model, p1, p2, tc)
    if (present(message)) message = last_message()
  end function gr_trace_record_set_restitution_law

  !> Writes the end record and closes the file; `sim` receives the final state.
  function gr_trace_record_finish(rec, sim, message) result(st)
    type(gr_trace_recorder_t), intent(in) :: rec
    type(gr_simulation_t), intent(out) :: sim
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    st = c_trace_record_finish(rec%ptr, sim%ptr)
    if (present(message)) message = last_message()
  end function gr_trace_record_finish

  !> Releases a recorder (an unfinished trace is left without its end).
  subroutine gr_trace_recorder_destroy(rec)
    type(gr_trace_recorder_t), intent(inout) :: rec
    integer(c_int32_t) :: st
    st = c_trace_recorder_destroy(rec%ptr)
    rec%ptr = c_null_ptr
  end subroutine gr_trace_recorder_destroy

  function divergence_of(c) result(d)
    type(c_gr_divergence), intent(in) :: c
    type(gr_divergence_t) :: d
    d%event = c%event
    d%exact = c%exact /= 0
    d%last_agreeing = c%last_agreeing
    d%collision = c%collision
    d%field = c%field
    d%disk = disk_index(c%disk)
    d%component = c%component + 1
    d%expected_kind = c%expected_kind
    d%actual_kind = c%actual_kind
    d%expected_disks = disk_index(c%expected_disks)
    d%actual_disks = disk_index(c%actual_disks)
    d%expected_time = c%expected_time
    d%actual_time = c%actual_time
    d%expected_value = c%expected_value
    d%actual_value = c%actual_value
    d%difference = c%difference
    d%ulps = c%ulps
  end function divergence_of

  !> Replays the trace file with this library: GR_OK when the runs agree,
  !> GR_DIVERGED with the first divergence in `d` (and its description in
  !> `message`), or an error (GR_ERR_IO, GR_ERR_TRACE_*).
  function gr_trace_verify_file(path, d, message) result(st)
    character(len=*), intent(in) :: path
    type(gr_divergence_t), intent(out) :: d
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    type(c_gr_divergence) :: c
    st = c_trace_verify_file(trim(path) // c_null_char, c)
    if (st == GR_OK .or. st == GR_DIVERGED) d = divergence_of(c)
    if (present(message)) message = last_message()
  end function gr_trace_verify_file

  !> Compares two trace files; statuses as gr_trace_verify_file.
  function gr_trace_diff_files(a, b, d, message) result(st)
    character(len=*), intent(in) :: a, b
    type(gr_divergence_t), intent(out) :: d
    character(len=:), allocatable, intent(out), optional :: message
    integer(c_int32_t) :: st
    type(c_gr_divergence) :: c
    st = c_trace_diff_files(trim(a) // c_null_char, trim(b) // c_null_char, c)
    if (st == GR_OK .or. st == GR_DIVERGED) d = divergence_of(c)
    if (present(message)) message = last_message()
  end function gr_trace_diff_files

end module granular
