(set-logic QF_BV)
; 
(set-info :status unknown)
(declare-fun tod_limit () (_ BitVec 32))
(declare-fun tod_start () (_ BitVec 32))
(declare-fun tod_now () (_ BitVec 32))
(assert
 (and (and (bvult tod_now (_ bv88775244 32)) (bvult tod_start (_ bv88775244 32))) (bvult tod_limit (_ bv88775244 32))))
(assert
 (let ((?x31 ((_ zero_extend 32) tod_start)))
 (let ((?x36 (bvadd ((_ zero_extend 32) tod_limit) (ite (bvuge tod_limit tod_start) (_ bv0 64) (_ bv88775244 64)))))
 (let ((?x41 (bvadd ((_ zero_extend 32) tod_now) (ite (bvuge tod_now tod_start) (_ bv0 64) (_ bv88775244 64)))))
 (let (($x43 (bvult (bvsub ?x41 ?x31) (bvsub ?x36 ?x31))))
 (let (($x45 (bvule tod_start tod_now)))
 (let (($x47 (and $x45 (bvult tod_now tod_limit))))
 (and (distinct $x47 $x43) true))))))))
(check-sat)
