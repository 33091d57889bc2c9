/* proofs/spin/env.pml — the kernel's environment, composed with the generated kernel model.
 *
 * kernel_to_promela copies this file verbatim after the generated transition relation (the
 * constants C_*, M_*, O_*, FC_*, F_*, the label variables and KSTEP(class) come from there).
 * Seven processes deliver events; each delivery is one atomic step: the kernel takes one
 * transition of that event class, the sequencer's bookkeeping follows, and the per-step safety
 * assertions are checked on the labels of that transition.
 *
 *   sequencer  CMD: sends a sequenced ground command and, when it starts a mobility command,
 *              sends nothing more until that command's completion (paper §2)
 *   realtime   STOP_DRIVING at any time
 *   uplink     real-time KEEPOUT (add, clear) at any time, whatever runs
 *   ground     CLEAR_MOTION_ERROR at any time
 *   autonomy   proposes anything at any time (untrusted)
 *   world      sensor samples, resource changes, subsystem reports: faults strike at any time
 *   clock      ticks, including exactly at / one before / one after every deadline
 */

bool waiting = false;  /* the sequencer's command started and has had no completion yet */

#define ACTIVE(m) ((m) == M_STATIONARY || (m) == M_MOVING)

/* The LTL runs are compiled with spin -DLTL_ONLY: the per-step assertions are the safety run's
 * job, and an LTL run must report only its own property (pan -A would not do: it also silences
 * the assertion SPIN compiles a safety-shaped never claim into). */
#ifdef LTL_ONLY
#define check(e) skip
#else
#define check(e) assert(e)
#endif

/* The per-step safety invariants (tests/kernel/exhaustive checks the same on the code; here
 * they are checked again on the extracted model, composed with the environment). */
inline observe() {
  /* printed only when a trail is replayed (pan -r); kernel_states.txt names the state */
  printf("KERNEL class=%d -> state %d mode %d->%d admit=%d stop=%d veto=%d fault=%d/%d ",
         cls, ks, pmode, kmode, admit, stop_all, vetoed, fault, fclass);
  printf("cmp_new=%d cmp_act=%d nonfinite=%d progress=%d zone_ahead=%d breach=%d due=%d\n",
         cmp_new, cmp_act, nonfinite, progress, zone_ahead, breach, due);
  /* the sequencer learns that its command ended */
  if
  :: cmp_act != O_NONE -> waiting = false
  :: else -> skip
  fi;
  /* I1 KRN-ADM-001: admission only from Idle on a sequenced command or from Stationary on a
   * proposal, into Moving, with every resource granted before and after */
  check(!admit || (pmode == M_IDLE && (cls == C_SEQ_BOUNDED || cls == C_SEQ_UNBOUNDED))
                || (pmode == M_STATIONARY && cls == C_PROPOSAL));
  check(!admit || (kmode == M_MOVING && pre_res_ok && res_ok));
  /* I2 KRN-FLT-004 / KRN-FLT-003: a Motion fault stops and latches; a Goal fault that ends a
   * command stops and leaves the kernel Idle */
  check(fclass != FC_MOTION || (stop_all && kmode == M_LATCHED));
  check(!(fclass == FC_GOAL && fault != F_BUSY) || (stop_all && kmode == M_IDLE));
  /* I3: nothing but CLEAR_MOTION_ERROR leaves Latched, nothing admits there */
  check(pmode != M_LATCHED || cls == C_CLEAR || (kmode == M_LATCHED && !admit));
  check(pmode != M_LATCHED || cls != C_CLEAR || kmode == M_IDLE);
  /* I4 KRN-STP-001: STOP_DRIVING stops, succeeds, and ends the active command with STOPPED */
  check(cls != C_STOP || (stop_all && cmp_new == O_SUCCESS && !ACTIVE(kmode)));
  check(cls != C_STOP || !ACTIVE(pmode) || (cmp_act == O_GOAL && fault == F_STOPPED));
  /* I5 KRN-CMP-001: outcomes match the fault class; an active command never ends "vetoed";
   * the sequencer is waiting exactly while a command runs (so every started command gets its
   * one completion, and no completion arrives for a command that is not running) */
  check(cmp_act != O_MOTION || fclass == FC_MOTION);
  check(cmp_act != O_GOAL || fclass == FC_GOAL);
  check(cmp_new != O_MOTION || fclass == FC_MOTION);
  check(cmp_new != O_GOAL || fclass == FC_GOAL);
  check(cmp_act != O_VETOED);
  check(cmp_act == O_NONE || ACTIVE(pmode));
  check(waiting == ACTIVE(kmode));
  /* I6: a command runs only with every resource granted */
  check(!ACTIVE(kmode) || res_ok);
  /* I7 KRN-ADM-002: nothing carrying a NaN/inf is admitted */
  check(!(admit && nonfinite))
}

#define DELIVER(c) KSTEP(c); observe()

active proctype sequencer() {
  do
  :: !waiting ->
     atomic {
       if
       :: KSTEP(C_SEQ_BOUNDED)
       :: KSTEP(C_SEQ_UNBOUNDED)
       fi;
       waiting = (cmp_new == O_NONE);  /* no completion yet: it started */
       observe()
     }
  od
}

active proctype realtime() { do :: atomic { DELIVER(C_STOP) } od }
active proctype uplink()   { do :: atomic { DELIVER(C_UPLINK) } od }
active proctype ground()   { do :: atomic { DELIVER(C_CLEAR) } od }
active proctype autonomy() { do :: atomic { DELIVER(C_PROPOSAL) } od }
active proctype world()    { do :: atomic { DELIVER(C_WORLD) } od }
active proctype clock()    { do :: atomic { DELIVER(C_TICK) } od }
