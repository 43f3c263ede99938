"""mission progress and results

Revision ID: 0002
Revises: 0001
Create Date: 2026-12-12 06:36:26.438364
"""
from alembic import op
import sqlalchemy as sa


revision = '0002'
down_revision = '0001'
branch_labels = None
depends_on = None


def upgrade() -> None:
    with op.batch_alter_table('missions', schema=None) as batch_op:
        batch_op.add_column(sa.Column('progress', sa.Double(), nullable=False, server_default='0'))
        batch_op.add_column(sa.Column('result', sa.JSON(none_as_null=True), nullable=True))
        batch_op.add_column(sa.Column('error', sa.Text(), nullable=True))



def downgrade() -> None:
    with op.batch_alter_table('missions', schema=None) as batch_op:
        batch_op.drop_column('error')
        batch_op.drop_column('result')
        batch_op.drop_column('progress')

