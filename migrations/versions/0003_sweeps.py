"""sweep claims and compact chunk data

Revision ID: 0003
Revises: 0002
Create Date: 2026-12-14 09:00:00.000000

sweeps.claimed_by / heartbeat_at: which runner holds a sweep, so a killed server's sweeps
are resumed by the next one and never run twice at once. sweep_chunks.data: a chunk's
metric columns as one zlib-compressed float32 array (app.sweeps.columns).
"""
import sqlalchemy as sa
from alembic import op

revision = '0003'
down_revision = '0002'
branch_labels = None
depends_on = None


def upgrade() -> None:
    with op.batch_alter_table('sweeps', schema=None) as batch_op:
        batch_op.add_column(sa.Column('claimed_by', sa.String(length=120), nullable=True))
        batch_op.add_column(sa.Column('heartbeat_at', sa.DateTime(timezone=True), nullable=True))
    with op.batch_alter_table('sweep_chunks', schema=None) as batch_op:
        batch_op.add_column(sa.Column('data', sa.LargeBinary(), nullable=True))


def downgrade() -> None:
    with op.batch_alter_table('sweep_chunks', schema=None) as batch_op:
        batch_op.drop_column('data')
    with op.batch_alter_table('sweeps', schema=None) as batch_op:
        batch_op.drop_column('heartbeat_at')
        batch_op.drop_column('claimed_by')
