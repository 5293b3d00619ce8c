"""nbgrader configuration of the course (loaded by nbgrader from this folder, and by ``course release``/``grade``).

The course root is the repository: instructor notebooks in ``solutions/<lab>/``, released student
notebooks in ``labs/<lab>/``. ``course release`` runs ``nbgrader generate_assignment`` with this file
and a scratch root, so the repository never holds a gradebook or nbgrader's work folders.
"""
import os

c = get_config()  # noqa: F821  (provided by traitlets when nbgrader loads this file)

c.CourseDirectory.course_id = "feedback-control"
c.CourseDirectory.root = os.environ.get(
    "NBGRADER_COURSE_ROOT", os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
c.CourseDirectory.source_directory = "solutions"
c.CourseDirectory.release_directory = "labs"
c.CourseDirectory.submitted_directory = "submitted"
c.CourseDirectory.autograded_directory = "autograded"
c.CourseDirectory.feedback_directory = "feedback"
# Released stubs: the hint comment written just above a solution region stays; the region becomes this line.
c.ClearSolutions.code_stub = {"python": 'raise NotImplementedError("not yet done: replace this line with your code")'}
c.ClearSolutions.text_stub = "YOUR ANSWER HERE"
# A grade cell calls the autograder, which bounds each student call itself; this is the outer bound.
c.Execute.timeout = 120
c.Execute.interrupt_on_timeout = True
c.ExecutePreprocessor.kernel_name = "python3"
