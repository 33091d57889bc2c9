(set-logic QF_BV)
; 
(set-info :status unknown)
(declare-fun T_start () (_ BitVec 64))
(declare-fun T_now () (_ BitVec 64))
(declare-fun timeout () (_ BitVec 32))
(assert
 (and (bvuge T_now T_start) (bvult (bvsub T_now T_start) (_ bv4294967296 64))))
(assert
 (let ((?x10 (bvsub T_now T_start)))
 (let (($x16 (bvuge ?x10 ((_ zero_extend 32) timeout))))
 (let (($x18 (bvult timeout (bvsub ((_ extract 31 0) T_now) ((_ extract 31 0) T_start)))))
 (and (distinct $x18 $x16) true)))))
(check-sat)
