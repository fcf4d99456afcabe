!> The Fortran module's `message` arguments carry the library's messages: after a
!> refused call the message is the C ABI's text (not empty, not garbage), and after
!> a call that succeeds it is empty. Prints one line per check and a summary line
!> `messages: N passed, M failed`; exits 1 on any failure.
program messages
  use, intrinsic :: iso_c_binding, only: c_int32_t, c_double, c_int64_t
  use granular
  implicit none

  type(gr_scene_t) :: scene
  type(gr_simulation_t) :: sim
  character(len=:), allocatable :: message
  integer(c_int32_t) :: st
  integer :: passed, failed

  passed = 0
  failed = 0

  ! A density no square array holds: the scene is made, the simulation refused.
  call expect(gr_scene_new_lattice(scene, 100, 5.0_c_double, message), GR_OK, 'new_lattice')
  call expect_empty('after GR_OK')
  st = gr_simulation_new(sim, scene, message)
  call expect(st, GR_ERR_OVERLAP, 'simulation_new (too dense)')
  call expect_text('do not fit on the regular array')
  ! The message survives the clean-up a host does before it reports.
  call gr_scene_destroy(scene)
  call expect_text('do not fit on the regular array')

  ! A setter's refusal names the argument.
  call expect(gr_scene_new_lattice(scene, 100, 0.25_c_double, message), GR_OK, 'new_lattice')
  call expect(gr_scene_set_thermalise(scene, 1.0e300_c_double, message), GR_ERR_INVALID_ARGUMENT, &
       'set_thermalise (1e300)')
  call expect_text('per_particle')
  call expect_text('1e300')
  call expect(gr_scene_set_seed(scene, 3_c_int64_t, message), GR_OK, 'set_seed')
  call expect_empty('after GR_OK again')

  ! The simulation's setters refuse with the library's text too.
  call expect(gr_simulation_new(sim, scene, message), GR_OK, 'simulation_new')
  call expect(gr_simulation_set_tc(sim, -1.0_c_double, message), GR_ERR_INVALID_ARGUMENT, &
       'simulation_set_tc (-1)')
  call expect_text('tc')
  call expect(gr_simulation_set_restitution(sim, GR_LAW_MOMENTUM_EXCHANGE, 0.3_c_double, &
       message), GR_ERR_INVALID_ARGUMENT, 'simulation_set_restitution (r_M = 0.3)')
  call expect_text('r_M')
  call expect(gr_simulation_set_tc(sim, 1.0e-6_c_double, message), GR_OK, 'simulation_set_tc')
  call gr_simulation_destroy(sim)
  call gr_scene_destroy(scene)

  write (*, '(a,i0,a,i0,a)') 'messages: ', passed, ' passed, ', failed, ' failed'
  if (failed > 0) stop 1

contains

  subroutine expect(got, want, what)
    integer(c_int32_t), intent(in) :: got, want
    character(len=*), intent(in) :: what
    if (got == want) then
       passed = passed + 1
    else
       failed = failed + 1
       write (*, '(3a,i0,a,i0)') 'FAIL ', what, ': status ', got, ', expected ', want
    end if
  end subroutine expect

  subroutine expect_text(part)
    character(len=*), intent(in) :: part
    if (.not. allocated(message)) then
       failed = failed + 1
       write (*, '(2a)') 'FAIL message not allocated, expected: ', part
    else if (index(message, part) == 0) then
       failed = failed + 1
       write (*, '(4a)') 'FAIL message "', message, '" lacks: ', part
    else
       passed = passed + 1
       write (*, '(2a)') 'message: ', message
    end if
  end subroutine expect_text

  subroutine expect_empty(what)
    character(len=*), intent(in) :: what
    if (allocated(message)) then
       if (len(message) == 0) then
          passed = passed + 1
          return
       end if
    end if
    failed = failed + 1
    write (*, '(2a)') 'FAIL message not empty ', what
  end subroutine expect_empty

end program messages
