"""Plan a grasp of a cylinder with the BarrettHand, check it, and write the viewer page."""
import trigrasp

can = trigrasp.load_object("cylinder:0.03,0.12")            # radius, height [m]
plan = trigrasp.plan(can, hand="barrett8", planner="random", seed=1)  # = `trigrasp plan`
print(plan.status, plan.grasp.type, "J =", plan.grasp.quality.J)
print(plan.grasp.contact_points)                             # (n, 3) numpy array, object frame
q = trigrasp.quality(plan.grasp.contact_points, plan.grasp.contact_normals,
                     center=can.center, torque_scale=can.torque_scale)
assert q.to_dict() == plan.grasp.quality.to_dict()           # the planner reports what it scored
plan.write_page("grasp.html")                                # open it in a browser
