!> Golden-trajectory regression test for a Fortran host: record the run once,
!> commit the file, and verify it with every new build. The run and the command
!> line are those of examples/c/trace_golden.c:
!>
!>   trace_golden record FILE [--precision 32|64|128] [--poly] [--tc T]
!>   trace_golden verify FILE
!>
!> verify stops with code 0 when this build reproduces the file, 1 (printing the
!> first divergence) when it does not, 2 when the file cannot be read or is damaged.
program trace_golden
  use, intrinsic :: iso_c_binding, only: c_int32_t, c_int64_t, c_double
  use granular
  implicit none

  integer, parameter :: n = 400
  type(gr_scene_t) :: scene
  type(gr_simulation_t) :: sim, final
  type(gr_trace_recorder_t) :: rec
  type(gr_divergence_t) :: d
  character(len=:), allocatable :: message
  character(len=4096) :: mode, path, arg
  integer(c_int32_t) :: precision, st
  integer(c_int64_t) :: hash
  real(c_double) :: tc, diam(n), mass(n)
  logical :: poly
  integer :: i, nargs, ios

  call check(gr_check_abi(message), 'gr_check_abi')
  nargs = command_argument_count()
  if (nargs < 2) call usage()
  call get_command_argument(1, mode)
  call get_command_argument(2, path)

  select case (trim(mode))
  case ('verify')
     if (nargs /= 2) call usage()
     st = gr_trace_verify_file(trim(path), d, message)
     if (st == GR_DIVERGED) then
        write (*, '(3a,i0,a,i0)') 'GOLDEN TRAJECTORY MISMATCH in ', trim(path), &
             ': first divergence at event ', d%event, ', last agreeing event ', d%last_agreeing
        write (*, '(a)') message
        stop 1
     end if
     call check(st, 'gr_trace_verify_file')
     write (*, '(4a)') 'agree: ', trim(path), ' is reproduced by libgranular ', gr_version()
  case ('record')
     precision = GR_PRECISION_F64
     poly = .false.
     tc = 0
     i = 3
     do while (i <= nargs)
        call get_command_argument(i, arg)
        select case (trim(arg))
        case ('--poly')
           poly = .true.
        case ('--precision', '--tc')
           if (i == nargs) call usage()
           i = i + 1
           if (trim(arg) == '--tc') then
              call get_command_argument(i, arg)
              read (arg, *, iostat=ios) tc
           else
              call get_command_argument(i, arg)
              read (arg, *, iostat=ios) precision
           end if
           if (ios /= 0) call usage()
        case default
           call usage()
        end select
        i = i + 1
     end do
     call check(gr_scene_new_lattice(scene, n, 0.25_c_double, message), 'gr_scene_new_lattice')
     call check(gr_scene_set_seed(scene, 7_c_int64_t, message), 'gr_scene_set_seed')
     call check(gr_scene_set_thermalise(scene, 2.0_c_double, message), 'gr_scene_set_thermalise')
     call check(gr_scene_set_restitution(scene, GR_LAW_MOMENTUM_EXCHANGE, 0.9_c_double, message), &
          'gr_scene_set_restitution')
     call check(gr_scene_set_tc(scene, tc, message), 'gr_scene_set_tc')
     call check(gr_scene_set_precision(scene, precision, message), 'gr_scene_set_precision')
     if (poly) then
        do i = 1, n
           ! Disk i here is disk i - 1 of the C host: even C indices are the small ones.
           if (mod(i - 1, 2) == 0) then
              diam(i) = 0.02_c_double
           else
              diam(i) = 0.0275_c_double
           end if
           mass(i) = diam(i) * diam(i)
        end do
        call check(gr_scene_set_per_disk(scene, diam, mass, message), 'gr_scene_set_per_disk')
     end if
     call check(gr_simulation_new(sim, scene, message), 'gr_simulation_new')
     call gr_scene_destroy(scene)
     call check(gr_trace_record_start(sim, trim(path), GR_TRACE_COLLISIONS, 500_c_int64_t, &
          2000_c_int64_t, 'trace example: N = 400', rec, message), 'gr_trace_record_start')
     call gr_simulation_destroy(sim)
     call check(gr_trace_record_advance_collisions(rec, 1500_c_int64_t, message), &
          'gr_trace_record_advance_collisions')
     call check(gr_trace_record_set_restitution(rec, GR_LAW_MOMENTUM_EXCHANGE, 0.8_c_double, tc, &
          message), 'gr_trace_record_set_restitution')
     call check(gr_trace_record_advance_collisions(rec, 1500_c_int64_t, message), &
          'gr_trace_record_advance_collisions')
     call check(gr_trace_record_finish(rec, final, message), 'gr_trace_record_finish')
     call gr_trace_recorder_destroy(rec)
     call check(gr_state_hash(final, hash, message), 'gr_state_hash')
     call gr_simulation_destroy(final)
     write (*, '(4a)') 'recorded ', trim(path), ': final state hash ', gr_hex(hash)
  case default
     call usage()
  end select

contains

  subroutine check(status, what)
    integer(c_int32_t), intent(in) :: status
    character(len=*), intent(in) :: what
    if (status == GR_OK) return
    write (*, '(3a)') what, ': ', gr_status_string(status)
    if (allocated(message)) write (*, '(2a)') '  ', message
    stop 2
  end subroutine check

  subroutine usage()
    write (*, '(a)') 'usage: trace_golden record FILE [--precision 32|64|128] [--poly] [--tc T]'
    write (*, '(a)') '       trace_golden verify FILE'
    stop 2
  end subroutine usage

end program trace_golden
