(set-logic QF_BV)
; 
(set-info :status unknown)
(declare-fun timeout () (_ BitVec 32))
(declare-fun T_now () (_ BitVec 64))
(declare-fun T_start () (_ BitVec 64))
(assert
 (and (bvugt T_start T_now) (bvule (bvsub T_start T_now) (bvsub (_ bv4294967296 64) ((_ zero_extend 32) timeout)))))
(assert
 (let (($x18 (bvult timeout (bvsub ((_ extract 31 0) T_now) ((_ extract 31 0) T_start)))))
 (not $x18)))
(check-sat)
