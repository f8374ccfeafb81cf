# SPDX-License-Identifier: GPL-3.0-or-later
"""The HOA `model.detections` protobuf schema (reference 1a) built at run time with the
`google.protobuf` module, so no protoc or generated code is needed. Used by make_fixtures.py and
by the interop test (tests/core/io/hoa_interop.py)."""
from google.protobuf import descriptor_pb2, descriptor_pool, message_factory

F = descriptor_pb2.FieldDescriptorProto


def _message(fdp, name, fields):
    m = fdp.message_type.add(name=name)
    for number, (fname, ftype, type_name, repeated) in enumerate(fields, start=1):
        f = m.field.add(name=fname, number=number, type=ftype,
                        label=F.LABEL_REPEATED if repeated else F.LABEL_OPTIONAL)
        if type_name:
            f.type_name = '.model.detections.' + type_name


def _build():
    fdp = descriptor_pb2.FileDescriptorProto(name='types.proto', package='model.detections',
                                             syntax='proto3')
    for name, values in (('HandState', ['NO_CONTACT', 'SELF_CONTACT', 'ANOTHER_PERSON',
                                        'PORTABLE_OBJECT', 'STATIONARY_OBJECT']),
                         ('HandSide', ['LEFT', 'RIGHT'])):
        e = fdp.enum_type.add(name=name)
        for number, value in enumerate(values):
            e.value.add(name=value, number=number)
    _message(fdp, 'FloatVector', [('x', F.TYPE_FLOAT, None, False), ('y', F.TYPE_FLOAT, None, False)])
    _message(fdp, 'BBox', [(n, F.TYPE_FLOAT, None, False) for n in ('left', 'top', 'right', 'bottom')])
    _message(fdp, 'HandDetection', [('bbox', F.TYPE_MESSAGE, 'BBox', False),
                                    ('score', F.TYPE_FLOAT, None, False),
                                    ('state', F.TYPE_ENUM, 'HandState', False),
                                    ('object_offset', F.TYPE_MESSAGE, 'FloatVector', False),
                                    ('side', F.TYPE_ENUM, 'HandSide', False)])
    _message(fdp, 'ObjectDetection', [('bbox', F.TYPE_MESSAGE, 'BBox', False),
                                      ('score', F.TYPE_FLOAT, None, False)])
    _message(fdp, 'Detections', [('video_id', F.TYPE_STRING, None, False),
                                 ('frame_number', F.TYPE_INT32, None, False),
                                 ('hands', F.TYPE_MESSAGE, 'HandDetection', True),
                                 ('objects', F.TYPE_MESSAGE, 'ObjectDetection', True)])
    pool = descriptor_pool.DescriptorPool()
    pool.Add(fdp)
    desc = pool.FindMessageTypeByName('model.detections.Detections')
    if hasattr(message_factory, 'GetMessageClass'):
        return message_factory.GetMessageClass(desc)
    return message_factory.MessageFactory(pool).GetPrototype(desc)


Detections = _build()


def make_frame(video_id, frame_number, hands, objects):
    """hands: (l, t, r, b, score, state, dx, dy, side); objects: (l, t, r, b, score)."""
    d = Detections(video_id=video_id, frame_number=frame_number)
    for l, t, r, b, score, state, dx, dy, side in hands:
        h = d.hands.add(score=score, state=state, side=side)
        h.bbox.left, h.bbox.top, h.bbox.right, h.bbox.bottom = l, t, r, b
        h.object_offset.x, h.object_offset.y = dx, dy
    for l, t, r, b, score in objects:
        o = d.objects.add(score=score)
        o.bbox.left, o.bbox.top, o.bbox.right, o.bbox.bottom = l, t, r, b
    return d
