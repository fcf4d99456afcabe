!> A Fortran 2008 host of libgranular through the module bindings/fortran/granular.f90.
!>
!> Same run as examples/c/driver.c: N = 2500, rho* = 0.25, r_M = 0.9, seed 42,
!> thermalised for 5 collisions per particle, then 100000 collisions in several
!> advance calls; prints time, collision count, E/E0 and the state hash.
!>
!>   driver [--chunks K] [--checkpoint-after J] [--collisions C] [--precision B]
!>
!> Build (see bindings/README.md):
!>   gfortran -std=f2008 bindings/fortran/granular.f90 examples/fortran/driver.f90 \
!>     $(pkg-config --libs granular) -o driver
program driver
  use, intrinsic :: iso_c_binding, only: c_int8_t, c_int32_t, c_int64_t, c_double
  use granular
  implicit none

  type(gr_scene_t) :: scene
  type(gr_simulation_t) :: sim
  integer(c_int64_t) :: chunks, total, checkpoint_after, done, target, k
  integer(c_int8_t), allocatable :: bytes(:)
  character(len=:), allocatable :: message
  character(len=64) :: arg, val
  character(len=32) :: label
  real(c_double) :: t, e, e0
  integer(c_int64_t) :: ncol, hash
  integer :: i, nargs, ios
  integer(c_int32_t) :: precision

  chunks = 4
  total = 100000
  checkpoint_after = 0
  precision = GR_PRECISION_F64
  nargs = command_argument_count()
  i = 1
  do while (i <= nargs)
     call get_command_argument(i, arg)
     if (i + 1 > nargs) then
        write (*, '(3a)') 'option ', trim(arg), ' needs a value'
        stop 2
     end if
     call get_command_argument(i + 1, val)
     select case (trim(arg))
     case ('--chunks')
        read (val, *, iostat=ios) chunks
        if (ios /= 0 .or. chunks < 1) stop 2
     case ('--checkpoint-after')
        read (val, *, iostat=ios) checkpoint_after
        if (ios /= 0) stop 2
     case ('--collisions')
        read (val, *, iostat=ios) total
        if (ios /= 0) stop 2
     case ('--precision')
        ! 32, 64 or 128 bits; the library checks the value.
        read (val, *, iostat=ios) precision
        if (ios /= 0) stop 2
     case default
        write (*, '(a)') 'usage: driver [--chunks K] [--checkpoint-after J] [--collisions C]'
        stop 2
     end select
     i = i + 2
  end do

  ! The module and the library must agree on the ABI.
  call check(gr_check_abi(message), 'gr_check_abi')
  write (*, '(3a,i0,a)') 'libgranular ', gr_version(), ' (ABI ', GR_ABI_VERSION, '), Fortran host'

  call check(gr_scene_new_lattice(scene, 2500, 0.25_c_double, message), 'gr_scene_new_lattice')
  call check(gr_scene_set_seed(scene, 42_c_int64_t, message), 'gr_scene_set_seed')
  call check(gr_scene_set_thermalise(scene, 5.0_c_double, message), 'gr_scene_set_thermalise')
  call check(gr_scene_set_restitution(scene, GR_LAW_MOMENTUM_EXCHANGE, 0.9_c_double, message), &
       'gr_scene_set_restitution')
  call check(gr_scene_set_precision(scene, precision, message), 'gr_scene_set_precision')
  call check(gr_simulation_new(sim, scene, message), 'gr_simulation_new')
  call gr_scene_destroy(scene)
  call report('start')

  done = 0
  do k = 1, chunks
     target = total * k / chunks
     call check(gr_advance_collisions(sim, target - done, message=message), &
          'gr_advance_collisions')
     done = target
     write (label, '(a,i0)') 'chunk ', k
     call report(label)
     if (k == checkpoint_after) then
        call check(gr_checkpoint(sim, bytes, message), 'gr_checkpoint')
        call gr_simulation_destroy(sim)
        call check(gr_restore(sim, bytes, message), 'gr_restore')
        write (*, '(a,i0,a)') 'checkpointed (', size(bytes), ' bytes), destroyed and restored'
     end if
  end do

  call check(gr_time(sim, t, message), 'gr_time')
  call check(gr_collisions(sim, ncol, message), 'gr_collisions')
  call check(gr_kinetic_energy(sim, e, message), 'gr_kinetic_energy')
  call check(gr_initial_energy(sim, e0, message), 'gr_initial_energy')
  call check(gr_state_hash(sim, hash, message), 'gr_state_hash')
  write (*, '(a,es25.17)') 'time       ', t
  write (*, '(a,i0)') 'collisions ', ncol
  write (*, '(a,es25.17)') 'E/E0       ', e / e0
  write (*, '(2a)') 'hash       ', gr_hex(hash)
  call gr_simulation_destroy(sim)
  if (allocated(message)) deallocate (message)
  if (allocated(bytes)) deallocate (bytes)

contains

  !> Stops with the status and message unless status is GR_OK.
  subroutine check(status, what)
    integer(c_int32_t), intent(in) :: status
    character(len=*), intent(in) :: what
    if (status == GR_OK) return
    write (*, '(4a)') what, ': ', gr_status_string(status), ''
    if (allocated(message)) write (*, '(2a)') '  ', message
    stop 1
  end subroutine check

  subroutine report(what)
    character(len=*), intent(in) :: what
    character(len=14) :: column
    column = what
    call check(gr_time(sim, t, message), 'gr_time')
    call check(gr_collisions(sim, ncol, message), 'gr_collisions')
    call check(gr_kinetic_energy(sim, e, message), 'gr_kinetic_energy')
    call check(gr_initial_energy(sim, e0, message), 'gr_initial_energy')
    call check(gr_state_hash(sim, hash, message), 'gr_state_hash')
    write (*, '(a,a,es25.17,a,i8,a,es25.17,2a)') column, ' t = ', t, '  N_col = ', ncol, &
         '  E/E0 = ', e / e0, '  hash = ', gr_hex(hash)
  end subroutine report

end program driver
